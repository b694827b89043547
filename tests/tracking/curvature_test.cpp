// Curvature against core::BodyWave::curvature (the analytic κ of the travelling sine on an
// inextensible body), including its sign: κ > 0 where the body is concave on the animal's left.
#include "tracking/curvature.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/body_wave.hpp"
#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tracking/synthetic_wave.hpp"

namespace scincus::tracking {
namespace {

using testing::SyntheticWave;

SyntheticWave dense_markers(int markers) {
  SyntheticWave spec;
  spec.noise_m = 0.0;
  spec.frames = 20;
  spec.markers = markers;
  spec.first_s_fraction = 0.0;
  spec.last_s_fraction = 1.0;
  return spec;
}

// With the markers' body positions known, a natural cubic spline's curvature converges at second
// order in the spacing; 41 markers on 100 mm (h = 2.5 mm, κ ≈ 100 /m) leave ≈ 2 % of κ_max
// inside the body (ends excluded: the natural end condition forces κ = 0 there).
TEST(Curvature, SplineMatchesBodyWave) {
  const SyntheticWave spec = dense_markers(41);
  const auto tracks = testing::make_tracks(spec);
  const core::BodyWave body(spec.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
  CurvatureOptions options;
  for (int m = 0; m < spec.markers; ++m)
    options.marker_positions_s_m.push_back(spec.length_m * m / (spec.markers - 1));
  options.positions_s_m = {0.02, 0.035, 0.05, 0.065, 0.08};
  const core::Field kappa = spline_curvature(tracks, options);
  EXPECT_EQ(kappa.sign_convention, core::kCurvatureSign);
  ASSERT_EQ(kappa.time_count(), spec.frames);
  const double kappa_max = 2 * M_PI * spec.a_over_lambda * 2 * M_PI / body.lambda_m();
  for (int f = 0; f < spec.frames; ++f) {
    for (int j = 0; j < kappa.position_count(); ++j) {
      const double truth = body.curvature(options.positions_s_m[j], kappa.times_s[f]);
      EXPECT_NEAR(kappa.values(f, j), truth, 0.03 * kappa_max) << "frame " << f << " s " << j;
    }
  }
}

// The chord-length parametrization (markers' body positions unknown) gives the same sign and
// nearly the same values; halving the spacing shrinks the error (convergence).
TEST(Curvature, ChordParametrizationConverges) {
  double errors[2];
  int index = 0;
  for (int markers : {21, 41}) {
    const SyntheticWave spec = dense_markers(markers);
    const auto tracks = testing::make_tracks(spec);
    const core::BodyWave body(spec.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
    CurvatureOptions options;
    options.positions_s_m = {0.03, 0.05, 0.07};
    const core::Field kappa = spline_curvature(tracks, options);
    double worst = 0.0;
    for (int f = 0; f < spec.frames; ++f)
      for (int j = 0; j < 3; ++j)
        worst =
            std::max(worst, std::abs(kappa.values(f, j) -
                                     body.curvature(options.positions_s_m[j], kappa.times_s[f])));
    errors[index++] = worst;
  }
  EXPECT_LT(errors[1], 0.5 * errors[0]);
}

// The turning angle between consecutive segments / the segment length ≈ κ at the middle marker.
TEST(Curvature, SegmentAnglesHaveTheSameSign) {
  const SyntheticWave spec = dense_markers(41);
  const auto tracks = testing::make_tracks(spec);
  const core::BodyWave body(spec.length_m, spec.a_over_lambda, spec.xi, spec.f_hz);
  const core::Field angles = segment_angles(tracks);
  ASSERT_EQ(angles.position_count(), 39);
  const double spacing = spec.length_m / 40;
  for (int f = 0; f < spec.frames; f += 5) {
    for (int i = 5; i < 35; i += 5) {
      const double truth = body.curvature(spacing * (i + 1), angles.times_s[f]);
      EXPECT_NEAR(angles.values(f, i) / spacing, truth, 0.05 * std::abs(truth) + 3.0);
    }
  }
}

TEST(Curvature, MissingMarkersGiveNaNNotGarbage) {
  SyntheticWave spec = dense_markers(10);
  auto tracks = testing::make_tracks(spec);
  for (int m = 0; m < 7; ++m) tracks.x_m(3, m) = tracks.y_m(3, m) = std::nan("");
  const core::Field kappa = spline_curvature(tracks);
  for (int j = 0; j < kappa.position_count(); ++j) EXPECT_TRUE(std::isnan(kappa.values(3, j)));
  EXPECT_TRUE(std::isfinite(kappa.values(4, 5)));
}

TEST(Curvature, StoredInTheTrialFile) {
  scincus::testing::TempDir dir;
  const auto tracks = testing::make_tracks(dense_markers(10));
  const core::Field kappa = spline_curvature(tracks);
  {
    core::TrialOutput output(dir / "trial.h5");
    write_curvature(output.file(), kappa, segment_angles(tracks));
    output.commit();
  }
  const core::Hdf5File file = core::open_trial(dir / "trial.h5");
  const core::Field back = core::read_field(file, "/kinematics", "curvature");
  EXPECT_EQ(back.sign_convention, core::kCurvatureSign);
  EXPECT_EQ(back.units, "1/m");
  EXPECT_EQ(back.time_count(), kappa.time_count());
  EXPECT_TRUE(file.exists("/kinematics/segment_angle/segment_angle"));
}

}  // namespace
}  // namespace scincus::tracking
