#include "airloads/input_error.hpp"

#include <charconv>
#include <cstdio>
#include <sstream>

namespace rotorcouple {
namespace {
std::string compose(const std::string& file, const std::string& location, const std::string& value,
                    const std::string& expected) {
  std::string message = file.empty() ? std::string("<input>") : file;
  if (!location.empty()) message += ": " + location;
  message += ": got " + value + "; expected " + expected;
  return message;
}
}  // namespace

InputError::InputError(std::string file, std::string location, std::string value,
                       std::string expected)
    : std::runtime_error(compose(file, location, value, expected)),
      file_(std::move(file)),
      location_(std::move(location)),
      value_(std::move(value)),
      expected_(std::move(expected)) {}

std::string line_column(std::size_t line, std::size_t column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

std::string round_trip_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string significant_text(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string number_for_message(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

std::string quoted_for_message(std::string_view text, std::size_t max_chars) {
  std::string out = "\"";
  for (const char c : text.substr(0, max_chars)) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", static_cast<unsigned>(byte));
      out += escaped;
    }
  }
  return out + (text.size() > max_chars ? "...\"" : "\"");
}

}  // namespace rotorcouple
