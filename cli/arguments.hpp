#pragma once
// Command-line arguments of the rotorcouple program: one subcommand, positional arguments and
// --options. Hand-written so that every error names the argument and what was expected.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace rotorcouple::cli {

// What a subcommand accepts: flags (--json) and options with a value (--alpha-deg 4).
struct ArgumentSpec {
  std::size_t min_positional = 0;
  std::size_t max_positional = 0;
  std::set<std::string> flags;    // names without the leading "--"
  std::set<std::string> options;  // names without the leading "--"
};

class Arguments {
 public:
  // Throws rotorcouple::InputError (location "command line") on unknown or malformed arguments.
  Arguments(const std::vector<std::string>& args, const ArgumentSpec& spec);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  // The option's value; given more than once, the last.
  std::optional<std::string> option(const std::string& name) const;
  // Every value of an option that may be repeated (--set A --set B), in order.
  std::vector<std::string> all(const std::string& name) const;
  // The option as a number; throws InputError naming the option when it is not one.
  std::optional<double> number(const std::string& name) const;
  std::optional<long> integer(const std::string& name) const;

 private:
  std::vector<std::string> positional_;
  std::set<std::string> flags_;
  std::map<std::string, std::vector<std::string>> options_;
};

}  // namespace rotorcouple::cli
