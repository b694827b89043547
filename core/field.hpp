#pragma once
// A scalar field over body position and time, such as curvature κ(s,t) or internal torque τ(s,t).
#include <string>
#include <vector>

#include "core/matrix.hpp"

namespace scincus::core {

struct Field {
  std::string name;                  // "curvature", "torque", ...
  std::string units;                 // "1/m", "N m", ...
  std::string sign_convention;       // stated in every file that carries a signed field
  std::vector<double> times_s;       // rows
  std::vector<double> positions_s_m; // columns: arc length from the snout
  RowMatrix values;                  // times × positions

  int time_count() const { return int(values.rows()); }
  int position_count() const { return int(values.cols()); }
};

inline constexpr const char* kCurvatureSign =
    "kappa > 0: body concave on the animal's left (left side shortened)";
inline constexpr const char* kTorqueSign =
    "tau > 0: internal torque bends the body toward the animal's left (shortens the left side)";

}  // namespace scincus::core
