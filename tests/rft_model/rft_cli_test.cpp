// `scincus rft`, `rft sweep`, `rft fit-forcelaw` through the real executable: JSON keys, the trial
// file group, and bad input (one-line message naming the field, non-zero exit, no output left).
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/hdf5_file.hpp"
#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::run_scincus;

TEST(RftCli, JsonHasTheIssueKeys) {
  const auto r = run_scincus("rft --a-over-lambda 0.22 --recoil --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"eta", "speed_bl_per_cycle", "lambda_over_L", "power_w", "cot",
                          "v_torque_over_v_curvature", "positions"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  ASSERT_EQ(j["positions"].size(), 5u);
  for (const auto& p : j["positions"]) {
    for (const char* key : {"s_svl", "onset_phase", "offset_phase", "phase_lag"}) {
      EXPECT_TRUE(p.contains(key)) << key;
    }
    EXPECT_GT(p["phase_lag"].get<double>(), -0.5);
    EXPECT_LE(p["phase_lag"].get<double>(), 0.5);
  }
  EXPECT_GT(j["eta"].get<double>(), 0.0);
  EXPECT_LT(j["eta"].get<double>(), 1.0);
}

TEST(RftCli, OutWritesModelGroupAndKeepsExistingGroups) {
  testing::TempDir dir;
  const auto trial = dir / "trial.h5";
  {
    core::TrialOutput out(trial, false);
    out.file().ensure_group("/meta");
    out.file().write_attribute("/meta", "animal", std::string("sf1"));
    out.commit();
  }
  const auto r = run_scincus("rft --recoil --positions-svl 0.5,0.9 --out '" + trial.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const core::Hdf5File file = core::open_trial(trial);
  EXPECT_TRUE(file.is_group("/meta"));
  EXPECT_TRUE(file.is_group("/model/rft"));
  const core::Field torque = core::read_field(file, "/model/rft", "torque");
  EXPECT_EQ(torque.units, "N m");
  EXPECT_EQ(torque.time_count(), 64);
  EXPECT_EQ(core::read_vector(file, "/model/rft/onset_phase_left").size(), 2u);
  EXPECT_EQ(file.read_double_attribute("/model/rft", "elements").value_or(0), 32.0);
  EXPECT_EQ(file.read_string_attribute("/model/rft", "law").value_or(""), "seed");
}

TEST(RftCli, SweepJsonHasRowsAndPeak) {
  testing::TempDir dir;
  const auto csv = dir / "sweep.csv";
  const auto r = run_scincus(
      "rft sweep --param a-over-lambda --from 0.05 --to 0.5 --steps 10 "
      "--head-drag plate --csv '" +
      csv.string() + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 10u);
  for (const char* key : {"a_over_lambda", "eta", "speed_bl_per_cycle"}) {
    EXPECT_TRUE(j["rows"][0].contains(key)) << key;
  }
  EXPECT_TRUE(j["peak_a_over_lambda"].is_number());
  EXPECT_TRUE(j["peak_speed_bl_per_cycle"].is_number());
  EXPECT_EQ(testing::line_count(testing::read_file(csv)), 11);
}

TEST(RftCli, FitForceLawWritesMedium) {
  testing::TempDir dir;
  std::ofstream csv(dir / "drag.csv");
  csv << "psi_deg,f_perp,f_par\n";
  // Exact seed-law data, C_S = 1, C_F = 0.2, C_L = 0.1, γ = 1.5 (constructed ground truth).
  for (double psi_deg = 0; psi_deg <= 90; psi_deg += 10) {
    const double psi = psi_deg * 3.14159265358979323846 / 180.0;
    const double beta0 = std::atan(1.5 * std::sin(psi));
    csv << psi_deg << "," << std::sin(beta0) << ","
        << 0.2 * std::cos(psi) + 0.1 * (1 - std::sin(psi)) << "\n";
  }
  csv.close();
  const auto medium = dir / "fitted.toml";
  const auto r = run_scincus("rft fit-forcelaw '" + (dir / "drag.csv").string() +
                             "' --law seed --json --out '" + medium.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["coefficients"]["gamma"]["value"].get<double>(), 1.5, 1e-6);
  EXPECT_NEAR(j["coefficients"]["c_f"]["value"].get<double>(), 0.2, 1e-6);
  EXPECT_TRUE(j["coefficients"]["c_s"].contains("se"));
  // The written medium drives the solver.
  const auto run = run_scincus("rft --medium '" + medium.string() + "' --json");
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

void expect_bad(const std::string& args, const std::string& needle) {
  const auto r = run_scincus(args);
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_EQ(testing::line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << " -> " << r.err;
}

TEST(RftCli, BadInputNamesTheField) {
  testing::TempDir dir;
  expect_bad("rft --medium '" + (dir / "nope.toml").string() + "'", "nope.toml");
  expect_bad("rft --law sticky", "--law");
  expect_bad("rft --length-mm -5", "--length-mm");
  expect_bad("rft --width-mm -1", "--width-mm");
  expect_bad("rft --a-over-lambda nan", "--a-over-lambda");
  expect_bad("rft --xi inf", "--xi");
  expect_bad("rft --head-drag lots", "--head-drag");
  expect_bad("rft --positions-svl 0.3,abc", "--positions-svl");
  std::ofstream(dir / "missing.toml") << "name = \"m\"\nsource = \"t\"\nlaw = \"seed\"\n"
                                         "c_s = 1\nc_f = 1\ngamma = 1\nreference_depth_m = 0.1\n";
  expect_bad("rft --medium '" + (dir / "missing.toml").string() + "'", "c_l");
  std::ofstream(dir / "syntax.toml") << "name = \"m\"\nsource = \"t\"\nlaw = = \"seed\"\n";
  expect_bad("rft --medium '" + (dir / "syntax.toml").string() + "'", "line 3");
  expect_bad("rft sweep --from 0.3 --to 0.1 --steps 5", "to = 0.1");
  expect_bad("rft sweep --param colour --from 0.1 --to 0.3 --steps 5", "--param");
  // A failed run leaves no output behind.
  const auto out = dir / "out.h5";
  expect_bad("rft --width-mm 0 --out '" + out.string() + "'", "--width-mm");
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto csv = dir / "s.csv";
  expect_bad("rft sweep --from 0.1 --to 0.3 --steps 1 --csv '" + csv.string() + "'", "steps");
  EXPECT_FALSE(std::filesystem::exists(csv));
}

}  // namespace
}  // namespace scincus
