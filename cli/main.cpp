// The rotorcouple program: see cli/application.hpp and DESIGN.md §5.
#include <iostream>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/application.hpp"

int main(int argc, char** argv) {
#if defined(__GLIBC__)
  // A periodic response of the comprehensive model allocates and frees a few hundred kB (the
  // march's work arrays, the acceleration's columns), and a trim or a benchmark asks for one
  // response after another. glibc's default gives the top of the heap back to the kernel as soon
  // as 128 kB of it are free and takes it again at the next response: a system call and fresh
  // zeroed pages every time, 4-8 % of a warm-started response's CPU time (perf, `rotorcouple
  // bench comprehensive`), and a figure that moved by up to 10 % with the heap's layout. Keep up
  // to 64 MB free instead.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
#endif
  std::vector<std::string> args(argv + 1, argv + argc);
  return rotorcouple::cli::run_application(args, std::cout, std::cerr);
}
