#include "core/config.hpp"

#include "core/atomic_output.hpp"
#include "core/error.hpp"

namespace scincus::core {

std::string where(const toml::node& node) {
  const auto& begin = node.source().begin;
  return "line " + std::to_string(begin.line) + ", column " + std::to_string(begin.column);
}

toml::table parse_toml(const std::string& text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    throw InputError(source_name,
                     "line " + std::to_string(begin.line) + ", column " +
                         std::to_string(begin.column),
                     "", "TOML syntax error: " + std::string(error.description()));
  }
}

toml::table load_toml(const std::filesystem::path& path) {
  return parse_toml(read_text_file(path), path.string());
}

}  // namespace scincus::core
