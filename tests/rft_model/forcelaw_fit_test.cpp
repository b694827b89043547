// Force-law fitting: the cost functor's derivatives, recovery of known coefficients, drag tables.
#include "rft_model/forcelaw_fit.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::rft {
namespace {

// Derivative check: the automatic Jacobian of DragResidual against central finite differences
// (step 1e-6 relative; the residual is smooth in the coefficients, so the difference error is
// O(h²) ≈ 1e-12 relative and 1e-6 leaves room for rounding).
TEST(ForceLawFit, CostFunctorDerivativesMatchFiniteDifferences) {
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction}) {
    for (double psi_deg : {0.0, 10.0, 45.0, 80.0, 90.0}) {
      DragResidual functor{law, core::deg_to_rad(psi_deg), 900.0, 300.0, 1.3};
      ceres::AutoDiffCostFunction<DragResidual, 2, 4> automatic(new DragResidual(functor));
      double p[4] = {1.0e4, 1.5e3, 1.25e3, 2.0};
      const double* parameters[1] = {p};
      double residual[2], jacobian[8];
      double* jacobians[1] = {jacobian};
      ASSERT_TRUE(automatic.Evaluate(parameters, residual, jacobians));
      for (int k = 0; k < 4; ++k) {
        const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
        double plus[4], minus[4], r_plus[2], r_minus[2];
        std::copy(p, p + 4, plus);
        std::copy(p, p + 4, minus);
        plus[k] += h;
        minus[k] -= h;
        functor(plus, r_plus);
        functor(minus, r_minus);
        for (int i = 0; i < 2; ++i) {
          const double numeric = (r_plus[i] - r_minus[i]) / (2.0 * h);
          EXPECT_NEAR(jacobian[i * 4 + k], numeric, 1e-6 * (1.0 + std::abs(numeric)))
              << to_string(law) << " psi " << psi_deg << " parameter " << k;
        }
      }
    }
  }
}

// Constructed ground truth: a drag table generated from known coefficients with Gaussian noise of
// 2 % of the broadside force; the fit must recover every coefficient within 3 standard errors
// (a 99.7 % interval, for each of the 4 coefficients and 2 laws with a fixed seed).
TEST(ForceLawFit, RecoversKnownCoefficientsWithinStandardErrors) {
  testing::TempDir dir;
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction}) {
    const LawCoefficients<double> truth{8000.0, 1200.0, 900.0, 1.7, 0.0, 0.0};
    std::mt19937 rng(law == ForceLaw::seed ? 11u : 12u);
    std::normal_distribution<double> noise(0.0, 0.02 * 8000.0);
    const auto path = dir / fmt::format("drag_{}.csv", to_string(law));
    std::ofstream csv(path);
    csv << "# units: psi_deg=deg, f_perp=kPa, f_par=kPa\npsi_deg,f_perp,f_par\n";
    for (int repeat = 0; repeat < 3; ++repeat) {
      for (double psi_deg = 0.0; psi_deg <= 90.0; psi_deg += 5.0) {
        const auto m = law_magnitudes(law, truth, core::deg_to_rad(psi_deg));
        csv << psi_deg << "," << (m(0) + noise(rng)) / 1e3 << "," << (m(1) + noise(rng)) / 1e3
            << "\n";
      }
    }
    csv.close();
    const ForceLawFit fit = fit_force_law(read_drag_table(path), law);
    EXPECT_EQ(fit.rows, 57);
    const std::pair<core::Estimate, double> checks[] = {
        {fit.c_s, truth.c_s}, {fit.c_f, truth.c_f}, {fit.c_l, truth.c_l}, {fit.gamma, truth.gamma}};
    for (const auto& [estimate, value] : checks) {
      ASSERT_TRUE(std::isfinite(estimate.se));
      EXPECT_GT(estimate.se, 0.0);
      EXPECT_LT(std::abs(estimate.value - value), 3.0 * estimate.se)
          << to_string(law) << " " << estimate.value << " vs " << value << " se " << estimate.se;
    }
    // The residual matches the noise level (0.02 × 8000 Pa = 160 Pa) within 25 %.
    EXPECT_NEAR(fit.rms_residual_pa, 160.0, 40.0);
    EXPECT_EQ(fit.medium.law, law);
  }
}

// Writes a drag table drawn from `truth` at ψ = 0, 15, …, 90° (the DEM calibration's angles),
// `repeats` rows per angle, with Gaussian noise of standard deviation `sigma_pa` on each value.
DragTable drawn_table(ForceLaw law, const LawCoefficients<double>& truth, int repeats,
                      double sigma_pa, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  DragTable table;
  table.source = "drawn.csv";
  for (int repeat = 0; repeat < repeats; ++repeat) {
    for (double psi_deg = 0.0; psi_deg <= 90.0; psi_deg += 15.0) {
      const auto m = law_magnitudes(law, truth, core::deg_to_rad(psi_deg));
      table.rows.push_back(
          {psi_deg, m(0) + sigma_pa * noise(rng), m(1) + sigma_pa * noise(rng), 0.0});
    }
  }
  return table;
}

// Constructed ground truth, noise-free: tables drawn from either law with C_L positive, zero and
// negative (−9 % of C_S, as fits of this law to grains give; the fit used to stop at C_L = 0 with a
// residual of ~1 % of the forces). Every coefficient must come back within 1e-3 of its own
// magnitude (C_L of 0 within 1e-3 of C_S), and the residual must vanish.
TEST(ForceLawFit, NoiseFreeTablesRecoverEitherLawIncludingNegativeCl) {
  const LawCoefficients<double> truths[] = {
      {8000.0, 1200.0, 900.0, 1.7, 0.0, 0.0},   // C_L > 0
      {8000.0, 1200.0, -720.0, 1.7, 0.0, 0.0},  // C_L = −9 % of C_S
      {8000.0, 1200.0, 0.0, 1.7, 0.0, 0.0},     // C_L = 0
      {1830.0, 990.0, -165.0, 1.43, 0.0, 0.0},  // a DEM-like medium, low anisotropy
      {3.0e4, 4.0e3, -2.7e3, 4.0, 0.0, 0.0},    // strong anisotropy, C_L = −9 % of C_S
  };
  std::mt19937 rng(1u);
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction}) {
    for (const auto& truth : truths) {
      const ForceLawFit fit = fit_force_law(drawn_table(law, truth, 1, 0.0, rng), law);
      const std::pair<core::Estimate, double> checks[] = {{fit.c_s, truth.c_s},
                                                          {fit.c_f, truth.c_f},
                                                          {fit.c_l, truth.c_l},
                                                          {fit.gamma, truth.gamma}};
      for (const auto& [estimate, value] : checks) {
        const double tolerance = 1e-3 * (value == 0.0 ? truth.c_s : std::abs(value));
        EXPECT_NEAR(estimate.value, value, tolerance)
            << to_string(law) << " C_S " << truth.c_s << " C_L " << truth.c_l;
      }
      EXPECT_LT(fit.rms_residual_pa, 1e-6 * truth.c_s) << to_string(law) << " C_L " << truth.c_l;
      EXPECT_TRUE(fit.active_bounds.empty()) << fit.message;
      EXPECT_NO_THROW(validate(fit.medium, "fit")) << to_string(law) << " C_L " << truth.c_l;
    }
  }
}

// Constructed ground truth with noise: over 200 noise seeds per law (tables of 7 angles × 3
// repeats, noise 2 % of C_S on every value, C_L = −9 % of C_S), the interval estimate ± 2 SE must
// cover the true coefficient in about 95 % of the seeds. With 38 degrees of freedom the nominal
// coverage of ± 2 SE is 94.8 %; over 200 seeds its binomial standard deviation is 1.6 %, so
// [0.90, 0.99] is a ± 3σ band. A wrong SE (say off by 1.5×) gives 82 % or 99.5 %.
TEST(ForceLawFit, TwoStandardErrorIntervalsCoverTheTruthInAbout95PercentOfSeeds) {
  const LawCoefficients<double> truth{8000.0, 1200.0, -720.0, 1.7, 0.0, 0.0};
  constexpr int kSeeds = 200;
  for (ForceLaw law : {ForceLaw::seed, ForceLaw::friction}) {
    int covered[4] = {0, 0, 0, 0};
    for (int seed = 0; seed < kSeeds; ++seed) {
      std::mt19937 rng(1000u + unsigned(seed) + (law == ForceLaw::friction ? 5000u : 0u));
      const ForceLawFit fit = fit_force_law(drawn_table(law, truth, 3, 0.02 * 8000.0, rng), law);
      const std::pair<core::Estimate, double> checks[] = {{fit.c_s, truth.c_s},
                                                          {fit.c_f, truth.c_f},
                                                          {fit.c_l, truth.c_l},
                                                          {fit.gamma, truth.gamma}};
      for (int k = 0; k < 4; ++k) {
        const auto& [estimate, value] = checks[k];
        ASSERT_TRUE(std::isfinite(estimate.se) && estimate.se > 0.0) << seed << " " << k;
        if (std::abs(estimate.value - value) <= 2.0 * estimate.se) ++covered[k];
      }
    }
    const char* names[4] = {"c_s", "c_f", "c_l", "gamma"};
    for (int k = 0; k < 4; ++k) {
      const double coverage = double(covered[k]) / kSeeds;
      EXPECT_GE(coverage, 0.90) << to_string(law) << " " << names[k];
      EXPECT_LE(coverage, 0.99) << to_string(law) << " " << names[k];
      std::printf("[ coverage ] %s %s: %.3f\n", std::string(to_string(law)).c_str(), names[k],
                  coverage);
    }
  }
}

// The only bound on C_L is F∥ ≥ 0: a table whose axial drag falls below zero toward ψ = 0 (drawn
// from C_F + C_L < 0, a law that pushes along the motion) must stop on that bound, say so, and
// still give a medium that passes validation (F∥ ≥ 0 at every angle, checked on a fine grid).
TEST(ForceLawFit, AxialDragBoundStopsAtZeroAndSaysSo) {
  const LawCoefficients<double> infeasible{8000.0, 1000.0, -1500.0, 1.7, 0.0, 0.0};
  std::mt19937 rng(3u);
  const ForceLawFit fit =
      fit_force_law(drawn_table(ForceLaw::seed, infeasible, 1, 0.0, rng), ForceLaw::seed);
  ASSERT_EQ(fit.active_bounds.size(), 1u) << fit.message;
  EXPECT_EQ(fit.active_bounds[0], "c_f + c_l >= 0");
  EXPECT_NE(fit.message.find("c_f + c_l >= 0"), std::string::npos) << fit.message;
  EXPECT_NEAR(fit.c_f.value + fit.c_l.value, 0.0, 1e-9 * infeasible.c_s);
  EXPECT_NO_THROW(validate(fit.medium, "fit"));
  const LawCoefficients<double> c = effective_coefficients(fit.medium);
  for (double psi_deg = 0.0; psi_deg <= 90.0; psi_deg += 0.5) {
    EXPECT_GE(law_magnitudes(ForceLaw::seed, c, core::deg_to_rad(psi_deg))(1), -1e-9 * c.c_s)
        << psi_deg;
  }
}

TEST(ForceLawFit, DepthColumnSetsReferenceDepthAndScales) {
  testing::TempDir dir;
  const LawCoefficients<double> truth{5000.0, 800.0, 600.0, 2.5, 0.0, 0.0};
  std::ofstream csv(dir / "d.csv");
  csv << "psi_deg,f_perp,f_par,depth_m\n";
  for (double depth : {0.05, 0.10}) {
    for (double psi_deg = 0.0; psi_deg <= 90.0; psi_deg += 10.0) {
      const auto m = law_magnitudes(ForceLaw::seed, truth, core::deg_to_rad(psi_deg));
      const double factor = depth / 0.075;  // exact data, reference depth = mean depth 0.075 m
      csv << psi_deg << "," << factor * m(0) << "," << factor * m(1) << "," << depth << "\n";
    }
  }
  csv.close();
  const ForceLawFit fit = fit_force_law(read_drag_table(dir / "d.csv"), ForceLaw::seed);
  EXPECT_NEAR(fit.medium.reference_depth_m, 0.075, 1e-15);
  EXPECT_NEAR(fit.c_s.value, truth.c_s, 1e-6 * truth.c_s);
  EXPECT_NEAR(fit.gamma.value, truth.gamma, 1e-6);
  // Exact data: the residual is set by Ceres's stopping tolerances, below 1e-6 of C_S.
  EXPECT_LT(fit.rms_residual_pa, 1e-6 * truth.c_s);
}

// A medium file is the fit of its checked-in drag table (change detector for both files).
void expect_medium_is_fit_of(const std::string& medium, const std::string& table) {
  const Medium m = load_medium(testing::source_dir() / medium);
  const ForceLawFit fit =
      fit_force_law(read_drag_table(testing::source_dir() / table), ForceLaw::seed);
  EXPECT_NEAR(fit.medium.c_s, m.c_s, 1e-6 * m.c_s) << medium;
  EXPECT_NEAR(fit.medium.c_f, m.c_f, 1e-6 * m.c_s) << medium;
  EXPECT_NEAR(fit.medium.c_l, m.c_l, 1e-6 * m.c_s) << medium;
  EXPECT_NEAR(fit.medium.gamma, m.gamma, 1e-6 * m.gamma) << medium;
  EXPECT_NEAR(fit.medium.reference_depth_m, m.reference_depth_m, 1e-12) << medium;
}

// The shipped DEM medium refits from bench/rft_model/dem_calibration/drag_glass_7p6cm_side.csv,
// and the three-bed fit beside it from the three beds' averaged side table.
TEST(ForceLawFit, Glass3mmDemMediumReproducesItsFit) {
  expect_medium_is_fit_of("rft_model/media/glass_3mm_dem.toml",
                          "bench/rft_model/dem_calibration/drag_glass_7p6cm_side.csv");
  expect_medium_is_fit_of("bench/rft_model/dem_calibration/glass_3mm_dem_three_beds.toml",
                          "bench/rft_model/dem_calibration/drag_glass_7p6cm_side_three_beds.csv");
}

TEST(DragTable, BadRowsNameLineAndColumn) {
  testing::TempDir dir;
  auto expect = [&](const std::string& text, const std::string& needle) {
    std::ofstream(dir / "t.csv") << text;
    try {
      read_drag_table(dir / "t.csv");
      FAIL() << text;
    } catch (const core::InputError& error) {
      EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
    }
  };
  expect("psi_deg,f_perp\n0,1\n", "missing column f_par");
  expect("psi_deg,f_perp,f_par\n0,1,2\n10,abc,2\n", "line 3, column f_perp");
  expect("psi_deg,f_perp,f_par\n95,1,2\n", "line 2, column psi_deg");
  expect("psi_deg,f_perp,f_par\n10,nan,2\n", "line 2, column f_perp");
  expect("# units: f_perp=furlongs\npsi_deg,f_perp,f_par\n", "furlongs");
}

}  // namespace
}  // namespace scincus::rft
