// The robot form's lab-frame wave (dem/robot_wave.hpp), against the serpenoid's closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/robot_wave.hpp"

namespace scincus::dem {
namespace {

// Analytic reference, a continuous serpenoid θ(s) = θmax sin(2π s/Λ): x' = cos θ, y' = sin θ.
// Expanding in Bessel functions (Jacobi–Anger), the mean of cos θ is J0(θmax), so λ/Λ = J0(θmax),
// and y = −(Λ/π) Σ_{m odd} J_m(θmax) cos(m u)/m, so A/Λ = (1/π) Σ_{m odd} J_m(θmax)/m.
double serpenoid_lambda_over_length(double theta) {
  return std::cyl_bessel_j(0.0, theta);
}
double serpenoid_a_over_lambda(double theta) {
  double sum = 0.0;
  for (int m = 1; m < 30; m += 2) sum += std::cyl_bessel_j(double(m), theta) / m;
  return sum / core::kPi / serpenoid_lambda_over_length(theta);
}

TEST(RobotWave, ManySegmentsMatchTheContinuousSerpenoid) {
  for (const double a_over_lambda : {0.1, 0.2, 0.3}) {
    const RobotWave w = robot_wave(400, 1.0, a_over_lambda, 0.0);
    EXPECT_NEAR(w.a_over_lambda, a_over_lambda, 1e-9);
    EXPECT_NEAR(serpenoid_a_over_lambda(w.max_angle_rad), a_over_lambda, 2e-3) << a_over_lambda;
    EXPECT_NEAR(w.lambda_over_length, serpenoid_lambda_over_length(w.max_angle_rad), 2e-3);
  }
}

TEST(RobotWave, AtTheSameLargestSlopeASineIsWiderThanTheSerpenoid) {
  // A sine y = A sin(2πx/λ) at A/λ = 0.2 has largest slope atan(2π · 0.2); the robot's shape at
  // that angle has A/λ ≈ 0.16, so reaching 0.2 takes a larger angle and a shorter lab wavelength.
  const double sine_angle = std::atan(core::kTwoPi * 0.2);
  const RobotWave at_sine_angle =
      robot_wave(7, 1.0, 0.0, 2.0 * sine_angle * std::sin(core::kPi / 7));
  EXPECT_NEAR(at_sine_angle.a_over_lambda, serpenoid_a_over_lambda(sine_angle), 3e-3);
  EXPECT_LT(at_sine_angle.a_over_lambda, 0.17);
  const RobotWave w = robot_wave(7, 1.0, 0.2, 0.0);
  EXPECT_GT(w.max_angle_rad, sine_angle + 0.1);
  EXPECT_LT(w.lambda_over_length, serpenoid_lambda_over_length(sine_angle));
  // The joint amplitude of the formula: β0 = 2 θmax sin(πξ/N)/ξ.
  EXPECT_NEAR(w.beta0_rad, 2.0 * w.max_angle_rad * std::sin(core::kPi / 7), 1e-12);
}

TEST(RobotWave, SegmentCountBarelyChangesTheLabShape) {
  // The exact joint phases make the joint points lie on the serpenoid whatever N is.
  const RobotWave coarse = robot_wave(7, 1.0, 0.2, 0.0), fine = robot_wave(50, 1.0, 0.2, 0.0);
  EXPECT_NEAR(coarse.max_angle_rad, fine.max_angle_rad, 0.02);
  EXPECT_NEAR(coarse.lambda_over_length, fine.lambda_over_length, 0.01);
}

TEST(RobotWave, UnreachableRatioIsRefusedNamingTheField) {
  try {
    robot_wave(7, 1.0, 5.0, 0.0);
    FAIL() << "A/lambda = 5 accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("swimmer.a_over_lambda"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace scincus::dem
