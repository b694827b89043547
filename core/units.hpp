#pragma once
// SI inside the code; these helpers convert at the boundary (command line, reports), where labs
// use mm, cm and ms. Names say the direction: mm_to_m(12.0) is 0.012.
#include <numbers>

namespace scincus::core {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kStandardGravity_m_s2 = 9.80665;

constexpr double mm_to_m(double mm) { return mm * 1e-3; }
constexpr double m_to_mm(double m) { return m * 1e3; }
constexpr double cm_to_m(double cm) { return cm * 1e-2; }
constexpr double ms_to_s(double ms) { return ms * 1e-3; }
constexpr double s_to_ms(double s) { return s * 1e3; }
constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }
// Pixels per millimetre (what labs calibrate) to pixels per metre (what files store).
constexpr double px_per_mm_to_px_per_m(double px_per_mm) { return px_per_mm * 1e3; }

}  // namespace scincus::core
