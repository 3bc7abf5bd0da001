#include "cli/arguments.hpp"

#include <charconv>
#include <cmath>

#include "airloads/input_error.hpp"

namespace rotorcouple::cli {
namespace {
std::string join_names(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& n : names)
    text += (text.empty() ? "--" : ", --") + n;
  return text.empty() ? "no options" : text;
}

[[noreturn]] void bad_argument(const std::string& value, const std::string& expected) {
  throw InputError("", "command line", "'" + value + "'", expected);
}
}  // namespace

Arguments::Arguments(const std::vector<std::string>& args, const ArgumentSpec& spec) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (spec.flags.count(name)) {
      if (inline_value) bad_argument(a, "--" + name + " without a value");
      flags_.insert(name);
    } else if (spec.options.count(name)) {
      if (inline_value) {
        options_[name].push_back(*inline_value);
      } else if (i + 1 < args.size()) {
        options_[name].push_back(args[++i]);
      } else {
        bad_argument(a, "a value after --" + name);
      }
    } else {
      std::set<std::string> all = spec.flags;
      all.insert(spec.options.begin(), spec.options.end());
      bad_argument(a, "one of " + join_names(all));
    }
  }
  if (positional_.size() < spec.min_positional || positional_.size() > spec.max_positional) {
    std::string got;
    for (const std::string& p : positional_)
      got += (got.empty() ? "" : " ") + p;
    throw InputError("", "command line", got.empty() ? "no arguments" : "'" + got + "'",
                     std::to_string(spec.min_positional) +
                         (spec.max_positional != spec.min_positional
                              ? " to " + std::to_string(spec.max_positional)
                              : std::string()) +
                         " positional argument(s)");
  }
}

std::optional<std::string> Arguments::option(const std::string& name) const {
  const auto it = options_.find(name);
  if (it == options_.end()) return std::nullopt;
  return it->second.back();
}

std::vector<std::string> Arguments::all(const std::string& name) const {
  const auto it = options_.find(name);
  return it == options_.end() ? std::vector<std::string>{} : it->second;
}

std::optional<double> Arguments::number(const std::string& name) const {
  const auto text = option(name);
  if (!text) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc() || end != text->data() + text->size() || !std::isfinite(value))
    bad_argument("--" + name + " " + *text, "a finite number after --" + name);
  return value;
}

std::optional<long> Arguments::integer(const std::string& name) const {
  const auto text = option(name);
  if (!text) return std::nullopt;
  long value = 0;
  const auto [end, ec] = std::from_chars(text->data(), text->data() + text->size(), value);
  if (ec != std::errc() || end != text->data() + text->size())
    bad_argument("--" + name + " " + *text, "an integer after --" + name);
  return value;
}

}  // namespace rotorcouple::cli
