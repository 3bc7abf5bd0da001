#pragma once
// The error every rotorcouple module throws for bad input. It names where the problem is
// (file and JSON pointer, or file:line:column), the offending value and what was expected,
// so that a user can fix the input without reading our code (DESIGN.md §3 "Errors").

#include <stdexcept>
#include <string>
#include <string_view>

namespace rotorcouple {

class InputError : public std::runtime_error {
 public:
  // file:     the file being read (empty for in-memory input);
  // location: a JSON pointer ("/rotors/0/radius_m") or "line L, column C";
  // value:    the offending value as the user wrote it (or a short description);
  // expected: what would have been accepted ("a number > 0 (metres)").
  InputError(std::string file, std::string location, std::string value, std::string expected);

  const std::string& file() const noexcept { return file_; }
  const std::string& location() const noexcept { return location_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& expected() const noexcept { return expected_; }

 private:
  std::string file_;
  std::string location_;
  std::string value_;
  std::string expected_;
};

// "line 12, column 15" in the form every text reader reports.
std::string line_column(std::size_t line, std::size_t column);

// A number as an error message shows it: 12 significant digits, enough to recognise the value
// the caller passed.
std::string number_for_message(double value);

// The shortest decimal text that reads back as the same double (std::to_chars: "0.3", "1e-06"):
// for numbers written to files, and for messages that must quote a value exactly.
std::string round_trip_text(double value);

// A number to `digits` significant digits ("%.*g"), for messages and tables that a person reads.
std::string significant_text(double value, int digits);

// Text from an input file as an error message shows it: in double quotes, with quotes and
// backslashes escaped and bytes that would garble a terminal written as \xNN; cut after
// max_chars characters (marked "...").
std::string quoted_for_message(std::string_view text,
                               std::size_t max_chars = static_cast<std::size_t>(-1));

}  // namespace rotorcouple

namespace rotorcouple::airloads {
// Bad input to the shared airloads library: airfoil tables, maps, geometry.
class AirloadsInputError : public InputError {
 public:
  using InputError::InputError;
};
}  // namespace rotorcouple::airloads
