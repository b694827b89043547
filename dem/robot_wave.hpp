// The robot joint formula's body shape in the lab frame: the joint amplitude that gives a declared
// amplitude-to-wavelength ratio, and the wavelength that the wave efficiency divides by.
#pragma once

#include <vector>

namespace scincus::dem {

// β_i = β0 ξ sin(2π ξ i / N − 2π f t) makes the segment directions sinusoidal in arc length (a
// serpenoid), not a sine in the lab: at the same largest slope its lab A/λ is smaller (0.162
// against a sine's 0.2 at atan(2π · 0.2)), and its lab wavelength is shorter than the body length
// per wave (λ/Λ = J0(θmax) in the continuum). A tracked animal's A/λ and λ, and the sandfish
// form's, are lab-frame quantities, so the robot form is specified and measured the same way.
struct RobotWave {
  double beta0_rad = 0.0;           // joint amplitude β0
  double max_angle_rad = 0.0;       // θmax, the largest segment angle to the mean direction
  double lambda_over_length = 0.0;  // lab-frame λ / body length (projected length per wave)
  double a_over_lambda = 0.0;       // lab-frame A/λ of the shape
};

// The segment directions of the robot formula at phase 2π f t, into phi (its size is the segment
// count N): phi[0] = 0, phi[i] = phi[i−1] + β_i with β_i = β0 ξ sin(2π ξ i / N − phase), joint i
// between segments i−1 and i (docs/REFERENCE.md §4).
void robot_segment_directions(double beta0_rad, double xi, double phase, std::vector<double>& phi);

// Steps: (1) if beta0_rad > 0 measure the shape it gives; (2) otherwise bisect θmax until the
// shape's lab A/λ equals a_over_lambda. The shape is measured over one period at the joint points:
// λ is the mean head-to-tail extent along the mean segment direction over ξ, A half the mean
// lateral peak-to-peak. Throws core::InputError naming `swimmer.a_over_lambda` when no serpenoid
// short of self-contact (θmax < 2 rad) reaches it.
RobotWave robot_wave(int segments, double xi, double a_over_lambda, double beta0_rad);

}  // namespace scincus::dem
