#pragma once
// Input errors: the user's problem to fix, so the message says which file, which field (or line),
// which value, and what was expected. apps/ catches InputError, prints what() on one line and exits 2.
#include <stdexcept>
#include <string>

namespace scincus::core {

class InputError : public std::runtime_error {
 public:
  // file: the input's path (may be empty for command-line values); field: dataset, column, key or
  // line; value: what was found; expected: the rule it broke.
  InputError(std::string file, std::string field, std::string value, std::string expected);

  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }
  const std::string& value() const { return value_; }
  const std::string& expected() const { return expected_; }

 private:
  std::string file_, field_, value_, expected_;
};

// A numerical method that could not deliver (a fit that did not converge, a root that does not
// exist): not bad input as such, but equally the user's to act on, so it is reported the same way.
class SolveError : public InputError {
 public:
  using InputError::InputError;
};

// Formats a double for an error message: shortest round-trip form, "nan"/"inf" spelled out.
std::string format_value(double value);

}  // namespace scincus::core
