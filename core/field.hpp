#pragma once
// A scalar field over body position and time, such as curvature κ(s,t) or internal torque τ(s,t).
#include <string>
#include <vector>

#include "core/matrix.hpp"

namespace scincus::core {

struct Field {
  std::string name;                   // "curvature", "torque", ...
  std::string units;                  // "1/m", "N m", ...
  std::string sign_convention;        // stated in every file that carries a signed field
  std::vector<double> times_s;        // rows
  std::vector<double> positions_s_m;  // columns: arc length from the snout
  RowMatrix values;                   // times × positions

  int time_count() const { return int(values.rows()); }
  int position_count() const { return int(values.cols()); }
};

// Sign conventions of the signed fields. Files store them in ASCII (a script reading the HDF5
// attribute may not expect UTF-8); figures and reports show them with the symbols.
inline constexpr const char* kCurvatureSign =
    "kappa > 0: body concave on the animal's left (left side shortened)";
inline constexpr const char* kTorqueSign =
    "tau > 0: internal torque bends the body toward the animal's left (shortens the left side)";

// The convention as a reader sees it (κ, τ); a convention this project did not write is returned
// as stored.
inline std::string typeset_sign_convention(const std::string& stored) {
  if (stored == kCurvatureSign)
    return "κ > 0: body concave on the animal's left (left side shortened)";
  if (stored == kTorqueSign) {
    return "τ > 0: internal torque bends the body toward the animal's left (shortens the left "
           "side)";
  }
  return stored;
}

}  // namespace scincus::core
