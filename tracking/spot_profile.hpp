#pragma once
// The spot the marker model's position iterations fit, tabulated against the squared distance
// ρ² from its centre: the projection of an opaque bead, a disc of radius R convolved with a
// Gaussian edge blur of SD s (the imaging chain: focal spot, intensifier, pixel). Exact for any
// s (not the straight-edge approximation): p(ρ) = ∫₀ᴿ (r / s²) exp(−(r² + ρ²) / 2s²) I₀(r ρ / s²)
// dr, so a large s turns it into the Gaussian of variance R²/4 + s² and a small s into a sharp
// disc.
#include <vector>

namespace scincus::tracking {

class SpotProfile {
 public:
  // Tabulated out to reach_px from the centre.
  SpotProfile(double radius_px, double edge_sigma_px, double reach_px);
  double edge_sigma_px() const { return edge_sigma_px_; }
  // The spot at ρ² = rho2 and its ∂/∂x0 divided by the offset u (the same for y).
  void at(double rho2, double& value, double& slope) const {
    const double position = rho2 < limit_ ? rho2 * kInverseStep : limit_ * kInverseStep;
    const auto k = static_cast<std::size_t>(position);
    const double w = position - double(k);
    value = (1 - w) * value_[k] + w * value_[k + 1];
    slope = (1 - w) * slope_[k] + w * slope_[k + 1];
  }

 private:
  static constexpr double kInverseStep = 16.0;  // table entries per px² of ρ²
  std::vector<float> value_, slope_;
  double limit_ = 0.0;  // last ρ² interpolated
  double edge_sigma_px_ = 0.0;
};

}  // namespace scincus::tracking
