// End to end: `scincus synth trial` builds a video + EMG trial whose bursts follow a known
// phase-lag pattern (constructed ground truth, stored in /truth); `scincus analyze` must recover
// it. `scincus batch` must survive a corrupted trial. These run the real executable.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/hdf5_file.hpp"
#include "core/phase.hpp"
#include "core/trial_file.hpp"
#include "report/html.hpp"
#include "tests/report/image_checks.hpp"
#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::run_scincus;
using testing::TempDir;

// One 1.2-s synthetic trial (300 frames at 250 fps, 3 Hz; bursts after a 0.3-s rest), shared by
// the suite.
class AnalyzeEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    // 512 x 512 px: at 320 x 320 the tracked curvature was too noisy for 0.03 cycles (0.08 seen).
    const auto synth = run_scincus("synth trial --out '" + (*dir_ / "trial").string() +
                                   "' --frames 300 --fps 250 --frequency 3 --seed 3 --width 512 "
                                   "--height 512 --emg-rest-s 0.3 --json");
    ASSERT_EQ(synth.exit_code, 0) << synth.err;
    truth_ = nlohmann::json::parse(synth.out)["truth"];
    std::ofstream config(*dir_ / "analysis.toml");
    // The lab knows how many markers it implanted: without the count the narrow tail's extra
    // candidates can be taken for markers (14 found instead of 10, see docs/tracking.md).
    config << "[analysis]\nsweep = false\n[tracking]\nmarkers = 10\n[emg]\nrest_window_s = 0.25\n"
              "[curvature]\n"
              "marker_positions_s_m = [0.005, 0.0144444, 0.0238889, 0.0333333, 0.0427778, "
              "0.0522222, 0.0616667, 0.0711111, 0.0805556, 0.09]\n";
    config.close();
    // One full analysis (video tracking included) shared by the checks below.
    before_ = testing::read_file(trial());
    analyze_ = run_scincus("analyze '" + trial() + "' --config '" + config_path() + "' --out '" +
                           report().string() + "' --json");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string trial() { return (*dir_ / "trial" / "trial.h5").string(); }
  static std::string config_path() { return (*dir_ / "analysis.toml").string(); }
  static std::string config() { return config_path(); }
  static std::filesystem::path report() { return *dir_ / "report"; }
  static inline TempDir* dir_ = nullptr;
  static inline nlohmann::json truth_;
  static inline std::string before_;
  static inline testing::CommandResult analyze_;
};

TEST_F(AnalyzeEndToEnd, RecoversThePhaseLagPatternAndWaveSpeeds) {
  // Tolerances from the issue: lags within 0.03 cycles of the generator's truth, v_EMG/v_curvature
  // within 10 %. The errors come from the tracked curvature (10 markers, spline) and the EMG onset
  // detector (≈ 5–10 ms at 15 dB SNR, i.e. ≈ 0.02 cycles at 3 Hz).
  const auto& result = analyze_;
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(testing::read_file(trial()), before_) << "analyze modified its input";
  const auto summary = nlohmann::json::parse(result.out);
  const auto& channels = truth_["emg"]["channels"];
  ASSERT_EQ(summary["electrodes"].size(), channels.size());
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const auto& e = summary["electrodes"][c];
    ASSERT_TRUE(e["measured_lag_mean"].is_number()) << e.dump();
    EXPECT_GE(e["n_cycles"].get<int>(), 2);
    const double error = core::wrap_phase(e["measured_lag_mean"].get<double>() -
                                          channels[c]["lag_cycles"].get<double>());
    EXPECT_LT(std::abs(error), 0.03) << e.dump();
    EXPECT_TRUE(e["predicted_lag_rft"].is_number());
  }
  const double ratio = summary["v_emg_over_v_curvature"].get<double>();
  const double true_ratio = truth_["emg"]["v_emg_over_v_curvature"].get<double>();
  EXPECT_NEAR(ratio / true_ratio, 1.0, 0.10);
  // Kinematics as in the tracking issue (the tracking suite owns the tight bounds): f to 1 %.
  ASSERT_TRUE(summary["kinematics"]["f_hz"].is_number());
  EXPECT_NEAR(summary["kinematics"]["f_hz"].get<double>(), 3.0, 0.03);

  // Every figure is a real image, every link of the report resolves.
  const auto report = AnalyzeEndToEnd::report();
  for (const char* name :
       {"phase_lag_vs_position", "onset_time_vs_position", "emg_bursts_curvature",
        "lateral_displacement_space_time", "curvature_space_time", "torque_space_time"}) {
    const auto png = report / "figures" / (std::string(name) + ".png");
    EXPECT_TRUE(report::testing::png_signature(png)) << name;
    EXPECT_GT(report::testing::png_grey_sd(png), 5.0) << name;
    EXPECT_GT(report::testing::svg_elements(report / "figures" / (std::string(name) + ".svg")), 10)
        << name;
    EXPECT_TRUE(std::filesystem::exists(report / "figures" / (std::string(name) + ".gp"))) << name;
  }
  const auto html = testing::read_file(report / "index.html");
  for (const auto& link : report::html_links(html)) {
    EXPECT_TRUE(std::filesystem::exists(report / link)) << link;
  }
  EXPECT_TRUE(std::filesystem::exists(report / "tables" / "comparison.csv"));
  // results.h5 holds the comparison and the input's groups.
  const auto file = core::open_trial(report / "results.h5");
  EXPECT_TRUE(file.exists("/comparison/phase_lag"));
  EXPECT_TRUE(file.exists("/truth"));
  EXPECT_TRUE(file.exists("/model/rft/torque"));
}

TEST_F(AnalyzeEndToEnd, TrialWithoutEmgRunsKinematicsAndSkipsTheComparison) {
  // A trial with only /meta and the marker tracks of the shared analysis (no EMG, no video).
  ASSERT_EQ(analyze_.exit_code, 0) << analyze_.err;
  TempDir work;
  {
    const auto results = core::open_trial(report() / "results.h5");
    core::TrialOutput output(work / "kinematics_only.h5", /*keep_existing=*/false);
    core::write_meta(output.file(), core::read_meta(results));
    core::write_tracks(output.file(), core::read_tracks(results));
    output.commit();
  }
  const auto result =
      run_scincus("analyze '" + (work / "kinematics_only.h5").string() + "' --config '" + config() +
                  "' --out '" + (work / "r").string() + "' --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["kinematics"]["eta"].is_number());
  bool said = false;
  for (const auto& why : summary["skipped"]) said |= why.get<std::string>().find("comparison") == 0;
  EXPECT_TRUE(said) << summary["skipped"].dump();
  EXPECT_TRUE(summary["electrodes"].empty());
  EXPECT_TRUE(std::filesystem::exists(work / "r" / "index.html"));
}

TEST_F(AnalyzeEndToEnd, EmgWithoutPositionsIsAClearError) {
  TempDir work;
  const auto copy = work / "no_positions.h5";
  std::filesystem::copy_file(trial(), copy);
  {
    core::Hdf5File file(copy, core::Hdf5File::Mode::read_write);
    const std::vector<double> none(5, std::nan(""));
    file.write_doubles("/emg/channels/s_svl", none.data(), {none.size()}, "SVL");
  }
  const auto result =
      run_scincus("analyze '" + copy.string() + "' --out '" + (work / "r").string() + "'");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("s_svl"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("no_positions.h5"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(work / "r"));
}

TEST_F(AnalyzeEndToEnd, BatchFinishesTheGoodTrialsWhenOneIsCorrupted) {
  TempDir work;
  std::filesystem::create_directories(work / "in");
  ASSERT_EQ(analyze_.exit_code, 0) << analyze_.err;
  // The shared analysis's results.h5 holds the marker tracks, so these trials need no video.
  std::filesystem::copy_file(report() / "results.h5", work / "in" / "a.h5");
  std::filesystem::copy_file(report() / "results.h5", work / "in" / "c.h5");
  {
    std::ofstream bad(work / "in" / "b.h5", std::ios::binary);
    bad << "this is not an HDF5 file";
  }
  const auto result = run_scincus("batch '" + (work / "in").string() + "' --config '" + config() +
                                  "' --out '" + (work / "out").string() + "'");
  EXPECT_NE(result.exit_code, 0);
  int error_lines = 0;
  for (std::size_t pos = result.err.find("error:"); pos != std::string::npos;
       pos = result.err.find("error:", pos + 1)) {
    ++error_lines;
  }
  EXPECT_EQ(error_lines, 1) << result.err;
  EXPECT_NE(result.err.find("b.h5"), std::string::npos) << result.err;
  EXPECT_TRUE(std::filesystem::exists(work / "out" / "a" / "index.html"));
  EXPECT_TRUE(std::filesystem::exists(work / "out" / "c" / "index.html"));
  EXPECT_FALSE(std::filesystem::exists(work / "out" / "b"));
  EXPECT_TRUE(std::filesystem::exists(work / "out" / "pooled" / "index.html"));
}

TEST(AnalyzeCommand, BadConfigKeyNamesFileKeyAndLine) {
  TempDir work;
  {
    std::ofstream config(work / "bad.toml");
    config << "[analysis]\nrtf = true\n";
  }
  const auto result = run_scincus("analyze nothing.h5 --config '" + (work / "bad.toml").string() +
                                  "' --out '" + (work / "r").string() + "'");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("analysis.rtf"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("line 2"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace scincus
