#pragma once
// Small helpers every subcommand shares: printing JSON, checking input paths.
#include <filesystem>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

namespace scincus::apps {

inline void print_json(const nlohmann::json& document) { std::cout << document.dump(2) << "\n"; }

// NaN and infinities are not JSON; they are printed as null so a parser never chokes.
inline nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace scincus::apps
