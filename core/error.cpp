#include "core/error.hpp"

#include <fmt/format.h>

namespace scincus::core {
namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& value,
                    const std::string& expected) {
  std::string where = file.empty() ? std::string("command line") : file;
  std::string message = where;
  if (!field.empty()) message += ": " + field;
  if (!value.empty()) message += " = " + value;
  if (!expected.empty()) message += ": " + expected;
  return message;
}
}  // namespace

InputError::InputError(std::string file, std::string field, std::string value,
                       std::string expected)
    : std::runtime_error(compose(file, field, value, expected)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)),
      expected_(std::move(expected)) {}

std::string format_value(double value) { return fmt::format("{}", value); }

}  // namespace scincus::core
