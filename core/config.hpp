#pragma once
// TOML configuration files: parsing with errors that name the file, line and column.
#include <filesystem>
#include <string>

#include <toml++/toml.h>

namespace scincus::core {

// Parses a TOML file; InputError naming file, line and column on a syntax error.
toml::table load_toml(const std::filesystem::path& path);
// Parses TOML text (the name is used in messages).
toml::table parse_toml(const std::string& text, const std::string& source_name);

// "line L, column C" of a node, for messages.
std::string where(const toml::node& node);

}  // namespace scincus::core
