#pragma once
// The travelling-wave fit as --json prints it (`scincus wave --json` and the kinematics of
// `scincus analyze --json`): every field of WaveParameters::visit_fields, in its shown unit, an
// Estimate as `key` and `key_se`.
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "core/json.hpp"
#include "core/wave.hpp"

namespace scincus::core {

inline nlohmann::json wave_json(const WaveParameters& wave) {
  nlohmann::json out = nlohmann::json::object();
  WaveParameters::visit_fields([&](const FieldInfo& f, auto member) {
    const auto& value = wave.*member;
    const std::string key = f.shown.json_key;
    using M = std::decay_t<decltype(value)>;
    if constexpr (std::is_same_v<M, Estimate>) {
      out[key] = number_or_null(value.value * f.shown.scale);
      out[key + "_se"] = number_or_null(value.se * f.shown.scale);
    } else if constexpr (std::is_same_v<M, double>) {
      out[key] = number_or_null(value * f.shown.scale);
    } else {
      out[key] = value;
    }
  });
  return out;
}

}  // namespace scincus::core
