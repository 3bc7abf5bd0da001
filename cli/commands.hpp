#pragma once
// One function per subcommand of the rotorcouple program (cli/command_*.cpp).

#include <iosfwd>
#include <string>
#include <vector>

#include "cli/arguments.hpp"

namespace rotorcouple::cli {

struct Command {
  std::string name;
  std::string synopsis;     // "check CASE.json [--json]"
  std::string description;  // one line for the help text
  ArgumentSpec spec;
  int (*run)(const Arguments&, std::ostream& out, std::ostream& err);
};

// Every subcommand, in the order the help text lists them.
const std::vector<Command>& commands();

int run_check(const Arguments&, std::ostream& out, std::ostream& err);
int run_airfoil(const Arguments&, std::ostream& out, std::ostream& err);
int run_trim(const Arguments&, std::ostream& out, std::ostream& err);
int run_cfd(const Arguments&, std::ostream& out, std::ostream& err);
int run_bench(const Arguments&, std::ostream& out, std::ostream& err);
int run_serve_request(const Arguments&, std::ostream& out, std::ostream& err);
int run_run(const Arguments&, std::ostream& out, std::ostream& err);
int run_sweep(const Arguments&, std::ostream& out, std::ostream& err);

}  // namespace rotorcouple::cli
