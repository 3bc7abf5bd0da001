#pragma once
// The Python 3 interpreter for tests that launch the file-adapter test programs.

#include <boost/process.hpp>
#include <string>

namespace rotorcouple::test {

// The interpreter itself (sys.executable), found once through PATH: a version-manager shim on
// PATH (pyenv) costs about a second per start, the interpreter a tenth of that, which keeps the
// suites fast. Empty if python3 is not on PATH.
inline const std::string& python3() {
  static const std::string interpreter = [] {
    const boost::filesystem::path shim = boost::process::search_path("python3");
    if (shim.empty()) return std::string();
    boost::process::ipstream out;
    boost::process::child child(shim, "-c", "import sys; print(sys.executable)",
                                boost::process::std_out > out);
    std::string line;
    std::getline(out, line);
    child.wait();
    return child.exit_code() == 0 && !line.empty() ? line : shim.string();
  }();
  return interpreter;
}

}  // namespace rotorcouple::test
