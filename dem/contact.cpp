#include "dem/contact.hpp"

#include <cmath>

namespace scincus::dem {

double hertz_max_overlap(double m_eff, double k, double speed) {
  return std::pow(5.0 * m_eff * speed * speed / (4.0 * k), 0.4);
}

double hertz_collision_time(double m_eff, double k, double speed) {
  // ∫0^1 (1 − u^{5/2})^{-1/2} du = B(2/5, 1/2) / (5/2).
  const double integral = std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) / 2.5;
  return 2.0 * hertz_max_overlap(m_eff, k, speed) / speed * integral;
}

double linear_collision_time(double m_eff, double k) {
  return M_PI * std::sqrt(m_eff / k);
}

}  // namespace scincus::dem
