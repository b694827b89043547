// The solve's force kernel and the shipped DEM-calibrated medium.
#include "rft_model/wrench_kernel.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "rft_model/forcelaw_fit.hpp"
#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::rft {
namespace {

// The analytic Jacobian ∂(F_x, F_y, M)/∂(v_x, v_y, ω) that Newton uses, against central finite
// differences of the kernel's own wrench (an independent numerical derivative), for every law,
// with and without the head plate, at several phases and rigid motions (including one where some
// elements' axial velocity changes sign). Step 1e-6 of the scale: truncation ≈ 1e-12, rounding
// ≈ 1e-10 of the entries; tolerance 1e-6 of the largest entry.
TEST(WrenchKernel, JacobianMatchesFiniteDifferences) {
  WaveSpec wave;
  wave.a_over_lambda = 0.25;
  SamplingOptions so;
  so.elements = 8;
  so.phases = 8;
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction, ForceLaw::low_reynolds}) {
    for (double head_drag : {0.0, 0.3}) {
      Body body;
      body.head_drag = head_drag;
      const Sampling g = sample_wave(body, wave, so);
      Medium medium = law == ForceLaw::low_reynolds ? low_reynolds_medium() : placeholder_medium();
      medium.law = law;
      std::optional<HeadDrag> head;
      if (head_drag > 0.0) head = HeadDrag{head_drag, body.width_m * body.width_m};
      WrenchKernel kernel(g, law, effective_coefficients(medium), head);
      const double v = g.wave_speed_m_s, w_scale = v / body.length_m;
      for (int j : {0, 3, 6}) {
        for (const Eigen::Vector3d& z :
             {Eigen::Vector3d(0.5 * v, 0.0, 0.0), Eigen::Vector3d(0.3 * v, 0.1 * v, 0.4 * w_scale),
              Eigen::Vector3d(0.9 * v, -0.2 * v, -1.0 * w_scale)}) {
          Eigen::Matrix3d analytic;
          kernel.wrench(j, z(0), z(1), z(2), &analytic);
          Eigen::Matrix3d numeric;
          const Eigen::Vector3d h(1e-6 * v, 1e-6 * v, 1e-6 * w_scale);
          for (int k = 0; k < 3; ++k) {
            Eigen::Vector3d zp = z, zm = z;
            zp(k) += h(k);
            zm(k) -= h(k);
            const Wrench p = kernel.wrench(j, zp(0), zp(1), zp(2));
            const Wrench m = kernel.wrench(j, zm(0), zm(1), zm(2));
            numeric.col(k) = Eigen::Vector3d(p.fx - m.fx, p.fy - m.fy, p.m - m.m) / (2 * h(k));
          }
          // Compare column-wise (columns have different units).
          for (int k = 0; k < 3; ++k) {
            const double scale = numeric.col(k).cwiseAbs().maxCoeff();
            EXPECT_LT((analytic.col(k) - numeric.col(k)).cwiseAbs().maxCoeff(), 1e-6 * scale)
                << to_string(law) << " head " << head_drag << " phase " << j << " column " << k;
          }
        }
      }
    }
  }
}

// The kernel's wrench equals the sum of element_force over the nodes (the reference form of the
// law, force_law.hpp), so the vectorized rewrite of the law changes nothing but rounding.
TEST(WrenchKernel, AgreesWithElementForce) {
  WaveSpec wave;
  wave.a_over_lambda = 0.3;
  SamplingOptions so;
  so.elements = 6;
  so.phases = 5;
  const Body body;
  const Sampling g = sample_wave(body, wave, so);
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction}) {
    Medium medium = placeholder_medium();
    medium.law = law;
    const LawCoefficients<double> c = effective_coefficients(medium);
    WrenchKernel kernel(g, law, c, std::nullopt);
    const double vx = 0.4 * g.wave_speed_m_s, vy = 0.05 * g.wave_speed_m_s, w = 0.3;
    for (int j = 0; j < g.phases; ++j) {
      const Wrench k = kernel.wrench(j, vx, vy, w);
      double fx = 0, fy = 0, m = 0, scale = 0;
      for (int i = 0; i < g.nodes; ++i) {
        const std::size_t n = std::size_t(j) * std::size_t(g.nodes) + std::size_t(i);
        const double ux = g.vx[n] + vx - w * g.dy[n], uy = g.vy[n] + vy + w * g.dx[n];
        const double ut = ux * g.c[n] + uy * g.sn[n], un = uy * g.c[n] - ux * g.sn[n];
        const Eigen::Vector2d f = element_force(law, c, ut, un);
        const double a = g.area[std::size_t(i)];
        const double nfx = a * (f(0) * g.c[n] - f(1) * g.sn[n]);
        const double nfy = a * (f(0) * g.sn[n] + f(1) * g.c[n]);
        fx += nfx;
        fy += nfy;
        m += g.dx[n] * nfy - g.dy[n] * nfx;
        scale += std::hypot(nfx, nfy);
      }
      EXPECT_NEAR(k.fx, fx, 1e-13 * scale);
      EXPECT_NEAR(k.fy, fy, 1e-13 * scale);
      EXPECT_NEAR(k.m, m, 1e-13 * scale * body.length_m);
    }
  }
}

// The shipped DEM medium is what its recorded drag table fits to (so the file and its provenance
// agree), and it says that it comes from a reduced bed.
TEST(Media, DemCalibratedMediumReproducesItsFit) {
  const Medium m =
      load_medium(testing::source_dir() / "rft_model/media/dem_glass_3mm_reduced.toml");
  EXPECT_EQ(m.law, ForceLaw::seed);
  EXPECT_NE(m.source.find("REDUCED"), std::string::npos) << m.source;
  const ForceLawFit fit =
      fit_force_law(read_drag_table(testing::source_dir() /
                                    "bench/rft_model/dem_calibration/drag_glass_reduced.csv"),
                    ForceLaw::seed);
  EXPECT_NEAR(fit.medium.c_s, m.c_s, 1e-4 * m.c_s);
  EXPECT_NEAR(fit.medium.c_f, m.c_f, 1e-4 * m.c_f);
  EXPECT_NEAR(fit.medium.c_l, m.c_l, 1e-4 * m.c_s);
  EXPECT_NEAR(fit.medium.gamma, m.gamma, 1e-4 * m.gamma);
  EXPECT_NEAR(fit.medium.reference_depth_m, m.reference_depth_m, 1e-12);
}

// Where the recoil solve does not reach the balance it says so (not_converged, with the residual)
// instead of returning numbers, and a sweep leaves those rows empty. With the DEM medium (no C_L
// term) Newton used to stall at some phases for A/λ ≲ 0.25; since the kernel's rest ramp and the
// fallbacks every row converges (RecoilBalance.DemMediumSweepConvergesAtEveryRow). The test does
// not require a failure, only that every row is either converged with a number or flagged
// without one.
TEST(Sweep, UnconvergedRecoilRowsHaveNoNumbers) {
  const Medium m =
      load_medium(testing::source_dir() / "rft_model/media/dem_glass_3mm_reduced.toml");
  PropulsionOptions o;
  o.recoil = true;
  const Sweep sweep =
      run_sweep(m, Body{}, WaveSpec{}, o, SweepParameter::a_over_lambda, 0.1, 0.4, 4);
  ASSERT_EQ(sweep.rows.size(), 4u);
  for (const SweepRow& row : sweep.rows) {
    if (row.termination == Termination::converged) {
      ASSERT_TRUE(row.eta.has_value());
      EXPECT_GT(*row.eta, 0.0);
    } else {
      EXPECT_EQ(row.termination, Termination::not_converged);
      EXPECT_FALSE(row.eta.has_value());
      EXPECT_FALSE(row.speed_bl_per_cycle.has_value());
      EXPECT_NE(row.message.find("did not reach the tolerance"), std::string::npos) << row.message;
    }
  }
  EXPECT_EQ(sweep.rows.back().termination, Termination::converged) << sweep.rows.back().message;
}

// A recoil sweep crossing a region with no forward-speed root (η ≥ 0 required, head 40× a plate)
// reports those rows as no_root, like the steady sweep.
TEST(Sweep, RecoilReportsRegionWithoutRoot) {
  PropulsionOptions o;
  o.recoil = true;
  o.eta_min = 0.0;
  Body body;
  body.head_drag = 40.0;
  const Sweep sweep = run_sweep(placeholder_medium(), body, WaveSpec{}, o,
                                SweepParameter::a_over_lambda, 0.02, 0.5, 7);
  ASSERT_FALSE(sweep.no_root_ranges.empty());
  EXPECT_NEAR(sweep.no_root_ranges.front().first, 0.02, 1e-12);
  for (const SweepRow& row : sweep.rows) {
    if (row.termination == Termination::no_root) {
      EXPECT_FALSE(row.eta.has_value());
      EXPECT_NE(row.message.find("no forward speed"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace scincus::rft
