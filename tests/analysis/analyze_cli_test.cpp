// End to end: `scincus synth trial` builds a video + EMG trial whose bursts follow a known
// phase-lag pattern (constructed ground truth, stored in /truth); `scincus analyze` must recover
// it. `scincus batch` must survive a corrupted trial. These run the real executable.
#include <cmath>
#include <cstdio>
#include <cstdlib>  // setenv: the bed cache folder for the child
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/hdf5_file.hpp"
#include "core/phase.hpp"
#include "core/trial_file.hpp"
#include "report/html.hpp"
#include "tests/report/image_checks.hpp"
#include "tests/support/shared_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::run_scincus;
using testing::TempDir;

// One 1.2-s synthetic trial (300 frames at 250 fps, 3 Hz; bursts after a 0.3-s rest) and its
// analysis, shared by the suite. CTest runs each test in its own process, so the trial and the
// analysis are kept in the build tree's test cache (testing::SharedFixture) and made once per
// build of the executable instead of once per test.
class AnalyzeEndToEnd : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixture_ = new testing::SharedFixture("analyze_e2e_v2", [](const std::filesystem::path& dir) {
      // 512 x 512 px: at 320 x 320 the tracked curvature was too noisy for 0.03 cycles (0.08 seen).
      const auto synth = run_scincus("synth trial --out " + testing::quoted(dir / "trial") +
                                     " --frames 300 --fps 250 --frequency 3 --seed 3 --width 512 "
                                     "--height 512 --emg-rest-s 0.3 --json");
      if (synth.exit_code != 0) return "synth trial: " + synth.err;
      testing::write_file(dir / "truth.json", nlohmann::json::parse(synth.out)["truth"].dump());
      // The lab knows how many markers it implanted: without the count the narrow tail's extra
      // candidates can be taken for markers (see docs/tracking.md).
      testing::write_file(
          dir / "analysis.toml",
          "[analysis]\nsweep = false\n[tracking]\nmarkers = 10\n[emg]\nrest_window_s = 0.25\n"
          "[curvature]\n"
          "marker_positions_s_m = [0.005, 0.0144444, 0.0238889, 0.0333333, 0.0427778, "
          "0.0522222, 0.0616667, 0.0711111, 0.0805556, 0.09]\n");
      // One full analysis (video tracking included); the input's bytes are kept to show that
      // analyze did not modify it.
      std::filesystem::copy_file(dir / "trial" / "trial.h5", dir / "trial_before.h5");
      const auto analyze = run_scincus("analyze " + testing::quoted(dir / "trial" / "trial.h5") +
                                       " --config " + testing::quoted(dir / "analysis.toml") +
                                       " --out " + testing::quoted(dir / "report") + " --json");
      testing::write_file(dir / "analyze.json", analyze.out);
      return analyze.exit_code == 0 ? std::string() : "analyze: " + analyze.err;
    });
  }
  static void TearDownTestSuite() {
    delete fixture_;
    fixture_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(fixture_->ok()) << fixture_->error(); }
  static std::filesystem::path dir() { return fixture_->path(); }
  static std::string trial() { return (dir() / "trial" / "trial.h5").string(); }
  static std::string config() { return (dir() / "analysis.toml").string(); }
  static std::filesystem::path report() { return dir() / "report"; }
  static nlohmann::json truth() {
    return nlohmann::json::parse(testing::read_file(dir() / "truth.json"));
  }
  static inline testing::SharedFixture* fixture_ = nullptr;
};

TEST_F(AnalyzeEndToEnd, RecoversThePhaseLagPatternAndWaveSpeeds) {
  // Tolerances: lags within 0.03 cycles of the generator's truth, v_EMG/v_curvature
  // within 10 %. The errors come from the tracked curvature (10 markers, spline) and the EMG onset
  // detector (≈ 5–10 ms at 15 dB SNR, i.e. ≈ 0.02 cycles at 3 Hz).
  EXPECT_EQ(testing::read_file(trial()), testing::read_file(dir() / "trial_before.h5"))
      << "analyze modified its input";
  const auto summary = nlohmann::json::parse(testing::read_file(dir() / "analyze.json"));
  const auto truth_ = truth();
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

TEST_F(AnalyzeEndToEnd, SeparateVideoEmgAndMetaFilesGiveTheTrialFilesResult) {
  // The same recording handed over as a lab has it: the x-ray video, an EMG CSV with a time
  // column, META.toml, and the electrode map in the analysis configuration. Reference: the
  // analysis of the trial file that holds the same data.
  TempDir work;
  const auto source = core::open_trial(trial());
  const core::TrialMeta meta = core::read_meta(source);
  const core::XrayInfo xray = core::read_xray(source);
  const core::EmgRecording emg = core::read_emg(source);
  std::string csv = "time";
  for (const auto& channel : emg.channels) csv += "," + channel.name;
  csv += "\n";
  for (int i = 0; i < emg.sample_count(); ++i) {
    csv += fmt::format("{:.17g}", i / emg.fs_hz);
    for (int c = 0; c < emg.channel_count(); ++c) csv += fmt::format(",{:.17g}", emg.samples(c, i));
    csv += "\n";
  }
  testing::write_file(work / "emg.csv", csv);
  testing::write_file(work / "meta.toml",
                      fmt::format("animal = \"{}\"\ntrial = \"{}\"\nsvl_m = {:.17g}\n"
                                  "body_length_m = {:.17g}\nfps = {:.17g}\npx_per_mm = {:.17g}\n"
                                  "emg_time_offset_s = {:.17g}\n",
                                  meta.animal, meta.trial, meta.svl_m, meta.body_length_m, xray.fps,
                                  xray.px_per_m / 1e3, emg.time_offset_s));
  std::string electrodes;
  for (const auto& channel : emg.channels) {
    electrodes += fmt::format("[[electrodes]]\nchannel = \"{}\"\ns_svl = {:.17g}\nside = \"{}\"\n",
                              channel.name, channel.s_svl.value(),
                              channel.side.value() == core::Side::left ? "left" : "right");
  }
  testing::write_file(work / "analysis.toml", testing::read_file(config()) + electrodes);
  const auto result = run_scincus(
      "analyze --video " + testing::quoted(dir() / "trial" / "xray.avi") + " --emg " +
      testing::quoted(work / "emg.csv") + " --meta " + testing::quoted(work / "meta.toml") +
      " --config " + testing::quoted(work / "analysis.toml") + " --out " +
      testing::quoted(work / "r") + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto separate = nlohmann::json::parse(result.out);
  const auto reference = nlohmann::json::parse(testing::read_file(dir() / "analyze.json"));
  ASSERT_EQ(separate["electrodes"].size(), reference["electrodes"].size());
  for (std::size_t e = 0; e < reference["electrodes"].size(); ++e) {
    const auto& a = separate["electrodes"][e];
    const auto& b = reference["electrodes"][e];
    ASSERT_TRUE(a["measured_lag_mean"].is_number()) << a.dump();
    // The EMG clock is rebuilt from the CSV's time column: equal to printing precision.
    EXPECT_NEAR(a["measured_lag_mean"].get<double>(), b["measured_lag_mean"].get<double>(), 1e-6);
    EXPECT_EQ(a["n_cycles"], b["n_cycles"]);
  }
  EXPECT_NEAR(separate["kinematics"]["f_hz"].get<double>(),
              reference["kinematics"]["f_hz"].get<double>(), 1e-9);
  EXPECT_TRUE(std::filesystem::exists(work / "r" / "index.html"));
  for (const auto& entry : std::filesystem::directory_iterator(work.path())) {
    EXPECT_NE(entry.path().filename().string().front(), '.')
        << entry.path() << ": the assembled trial and staging folders are removed";
  }
}

TEST_F(AnalyzeEndToEnd, TrialWithoutEmgRunsKinematicsAndSkipsTheComparison) {
  // A trial with only /meta and the marker tracks of the shared analysis (no EMG, no video).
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

TEST_F(AnalyzeEndToEnd, BatchFailsATrialWhoseVideoIsMissingWithItsReason) {
  TempDir work;
  std::filesystem::create_directories(work / "in");
  std::filesystem::copy_file(report() / "results.h5", work / "in" / "a.h5");
  // The synthetic trial names its video relative to its folder and holds no marker tracks: moved
  // without the video, it has no kinematics and must not enter the pool as EMG only.
  std::filesystem::copy_file(trial(), work / "in" / "moved.h5");
  const auto result = run_scincus("batch " + testing::quoted(work / "in") + " --config " +
                                  testing::quoted(config()) + " --out " +
                                  testing::quoted(work / "out") + " --json");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("moved.h5"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("/xray@source_path"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(work / "out" / "moved"));
  const auto json = nlohmann::json::parse(result.out);
  ASSERT_EQ(json["failed"].size(), 1u) << result.out;
  EXPECT_NE(json["failed"][0]["trial"].get<std::string>().find("moved.h5"), std::string::npos);
  EXPECT_EQ(json["trials"].size(), 1u);
  // One animal in the pool: its point label is singular.
  const std::string pooled =
      testing::read_file(work / "out" / "pooled" / "figures" / "pooled_phase_lag.gp");
  EXPECT_NE(pooled.find("\"1 animal\""), std::string::npos);
  EXPECT_EQ(pooled.find("1 animals"), std::string::npos);
}

// The report's figures as a lab would publish them (read from the scripts the renderings come
// from): EMG in µV, symbols for κ, legends below the axes, conventions in a caption, not on data.
TEST_F(AnalyzeEndToEnd, FiguresUseMicrovoltsSymbolsAndKeepTextOffTheData) {
  const std::string emg = testing::read_file(report() / "figures" / "emg_bursts_curvature.gp");
  EXPECT_NE(emg.find("EMG (µV)"), std::string::npos);
  EXPECT_NE(emg.find("κ (1/m)"), std::string::npos);
  EXPECT_EQ(emg.find("kappa"), std::string::npos);
  EXPECT_NE(emg.find("set multiplot layout"), std::string::npos);
  EXPECT_NE(emg.find("title \"grey: EMG"), std::string::npos);
  EXPECT_EQ(emg.find("graph 0.95"), std::string::npos) << "a note inside a panel";
  EXPECT_NE(emg.find("set ytics "), std::string::npos);
  EXPECT_NE(emg.find("set y2tics "), std::string::npos);
  const std::string lag = testing::read_file(report() / "figures" / "phase_lag_vs_position.gp");
  EXPECT_NE(lag.find("set key outside below"), std::string::npos);
  EXPECT_EQ(lag.find("set key top"), std::string::npos);
  const std::string kappa = testing::read_file(report() / "figures" / "curvature_space_time.gp");
  EXPECT_NE(kappa.find("κ > 0"), std::string::npos);
}

// The field of view tracking searched is stored with the tracks and drawn in the report.
TEST_F(AnalyzeEndToEnd, FieldOfViewIsStoredAndDrawn) {
  const std::string png = testing::read_file(report() / "figures" / "field_of_view.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(testing::read_file(report() / "index.html").find("figures/field_of_view.png"),
            std::string::npos);
  const auto info = run_scincus("info " + testing::quoted(report() / "results.h5"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("/tracking/field_of_view/boundary_px"), std::string::npos) << info.out;
}

TEST_F(AnalyzeEndToEnd, PooledSpeedVersusFrequencyHasEtaAsItsSlope) {
  // Constructed ground truth: the shared analysis's marker tracks replayed at 0.8, 1 and 1.25
  // times their frame rate are the same body wave at f scaled by that factor with λ unchanged, so
  // v_x / λ = η f exactly: the pooled regression's slope is η and its intercept 0.
  TempDir work;
  std::filesystem::create_directories(work / "in");
  const auto reference = nlohmann::json::parse(testing::read_file(dir() / "analyze.json"));
  const double eta = reference["kinematics"]["eta"].get<double>();
  int k = 0;
  for (const double factor : {0.8, 1.0, 1.25}) {
    const auto copy = work / "in" / fmt::format("t{}.h5", k++);
    std::filesystem::copy_file(report() / "results.h5", copy);
    core::Hdf5File file(copy, core::Hdf5File::Mode::read_write);
    const double fps = file.read_double_attribute(core::trial_paths::kTracking, "fps").value();
    file.write_attribute(core::trial_paths::kTracking, "fps", fps * factor);
  }
  const auto result =
      run_scincus("batch " + testing::quoted(work / "in") + " --config " +
                  testing::quoted(config()) + " --out " + testing::quoted(work / "out"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string csv =
      testing::read_file(work / "out" / "pooled" / "tables" / "pooled_regressions.csv");
  const auto row = csv.find("\nspeed_vs_frequency,");
  ASSERT_NE(row, std::string::npos) << csv;
  double slope = 0, slope_se = 0, intercept = 0, intercept_se = 0;
  int n = 0;
  ASSERT_EQ(std::sscanf(csv.c_str() + row + 20, "%lf,%lf,%lf,%lf,%d", &slope, &slope_se, &intercept,
                        &intercept_se, &n),
            5)
      << csv;
  EXPECT_EQ(n, 3);
  EXPECT_NEAR(slope, eta, 1e-4 * eta) << csv;
  EXPECT_NEAR(intercept, 0.0, 1e-3) << csv;
  for (const char* name : {"speed_vs_frequency", "intensity_vs_frequency", "pooled_phase_lag"}) {
    const auto png = work / "out" / "pooled" / "figures" / (std::string(name) + ".png");
    EXPECT_TRUE(report::testing::png_signature(png)) << name;
    EXPECT_GT(report::testing::png_grey_sd(png), 5.0) << name;
  }
}

TEST_F(AnalyzeEndToEnd, DemPredictionWhenTheConfigurationAsksForIt) {
  // The tiny sandfish scene (about 2000 grains) driven with the trial's fitted wave for one cycle:
  // the swimmer must move forward (η > 0) and its torque must yield a predicted lag per electrode
  // in the comparison, the trial file and the figure's data. Run twice with one bed cache: the
  // first prepares and keeps the bed, the second reuses it and predicts the same lags to the bit.
  TempDir work;
  testing::write_file(
      work / "dem.toml",
      "[analysis]\nsweep = false\ndem = true\ndem_cycles = 1.0\ndem_threads = 1\ndem_scene = " +
          nlohmann::json(std::string(SCINCUS_SOURCE_DIR) + "/dem/scenes/tiny_sandfish.toml")
              .dump() +
          "\n");
  ::setenv("SCINCUS_CACHE_DIR", (work / "cache").c_str(), 1);
  auto analyze = [&](const std::string& out) {
    const auto result = run_scincus("analyze " + testing::quoted(report() / "results.h5") +
                                    " --config " + testing::quoted(work / "dem.toml") + " --out " +
                                    testing::quoted(work / out) + " --json");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return nlohmann::json::parse(result.out);
  };
  const auto summary = analyze("r");
  const auto again = analyze("r2");
  ::unsetenv("SCINCUS_CACHE_DIR");
  ASSERT_TRUE(summary["dem"]["eta"].is_number()) << summary.dump();
  EXPECT_GT(summary["dem"]["eta"].get<double>(), 0.0);
  int predicted = 0;
  for (const auto& e : summary["electrodes"]) predicted += e["predicted_lag_dem"].is_number();
  EXPECT_GE(predicted, 3) << summary["electrodes"].dump();
  const auto file = core::open_trial(work / "r" / "results.h5");
  EXPECT_TRUE(file.exists("/model/dem/torque"));
  EXPECT_NE(testing::read_file(work / "r" / "figures" / "phase_lag_vs_position.gp")
                .find("DEM prediction"),
            std::string::npos);
  // The bed: prepared and kept under the cache folder, then read back from it.
  EXPECT_EQ(summary["dem"]["bed_source"], "prepared, cached") << summary["dem"].dump();
  EXPECT_EQ(again["dem"]["bed_source"], "cache") << again["dem"].dump();
  const std::string bed = summary["dem"]["bed_file"].get<std::string>();
  EXPECT_EQ(std::filesystem::path(bed).parent_path(), work / "cache" / "beds");
  EXPECT_TRUE(std::filesystem::is_regular_file(bed));
  EXPECT_EQ(again["dem"]["bed_file"], summary["dem"]["bed_file"]);
  EXPECT_EQ(again["dem"]["eta"], summary["dem"]["eta"]);
  // One simulated cycle gives no standard error of the lags: said, not left blank silently.
  EXPECT_EQ(summary["dem"]["cycles"], 1) << summary["dem"].dump();
  EXPECT_TRUE(summary["dem"]["lag_se_max_along_body"].is_null());
  EXPECT_TRUE(summary["electrodes"][0]["predicted_lag_dem_se"].is_null());
  EXPECT_NE(summary["warnings"].dump().find("standard error"), std::string::npos)
      << summary["warnings"].dump();
  for (std::size_t e = 0; e < summary["electrodes"].size(); ++e) {
    EXPECT_EQ(again["electrodes"][e]["predicted_lag_dem"],
              summary["electrodes"][e]["predicted_lag_dem"])
        << e;
  }
}

TEST_F(AnalyzeEndToEnd, DemWithoutASwimmerSceneIsAClearError) {
  TempDir work;
  // A scene that is neither a file nor a shipped scene: named, with the shipped ones listed.
  testing::write_file(work / "no_scene.toml",
                      "[analysis]\ndem = true\ndem_scene = \"sandfish_huge\"\n");
  auto result = run_scincus("analyze " + testing::quoted(report() / "results.h5") + " --config " +
                            testing::quoted(work / "no_scene.toml") + " --out " +
                            testing::quoted(work / "r"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("analysis.dem_scene"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("no_scene.toml"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("sandfish_reduced"), std::string::npos) << result.err;
  // No scene is the shipped default (accepted), and a bed file that does not exist is named.
  testing::write_file(work / "no_bed.toml",
                      "[analysis]\ndem = true\ndem_bed = \"missing_bed.h5\"\n");
  result =
      run_scincus("analyze " + testing::quoted(report() / "results.h5") + " --config " +
                  testing::quoted(work / "no_bed.toml") + " --out " + testing::quoted(work / "r"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("analysis.dem_bed"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("missing_bed.h5"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("analysis.dem_scene"), std::string::npos) << result.err;
  // A scene with a rod and no swimmer: named, and no output left behind.
  testing::write_file(work / "rod.toml", "[analysis]\ndem = true\ndem_scene = " +
                                             nlohmann::json(std::string(SCINCUS_SOURCE_DIR) +
                                                            "/dem/scenes/tiny_rod_drag.toml")
                                                 .dump() +
                                             "\n");
  result =
      run_scincus("analyze " + testing::quoted(report() / "results.h5") + " --config " +
                  testing::quoted(work / "rod.toml") + " --out " + testing::quoted(work / "r"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("[swimmer]"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("tiny_rod_drag.toml"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(work / "r"));
}

TEST_F(AnalyzeEndToEnd, OutputIntoAFolderOfTheUsersIsRefusedAndNothingIsTouched) {
  TempDir work;
  std::filesystem::create_directories(work / "thesis");
  testing::write_file(work / "thesis" / "draft.tex", "years of work");
  const auto before = testing::snapshot_files(work.path());
  const auto result =
      run_scincus("analyze " + testing::quoted(trial()) + " --config " + testing::quoted(config()) +
                  " --out " + testing::quoted(work / "thesis"));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_EQ(testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("thesis"), std::string::npos) << result.err;
  EXPECT_EQ(testing::snapshot_files(work.path()), before);
}

TEST_F(AnalyzeEndToEnd, OutputIntoTheFolderHoldingTheTrialAndItsVideoIsRefused) {
  TempDir work;
  std::filesystem::copy_file(trial(), work / "trial.h5");
  std::filesystem::copy_file(dir() / "trial" / "xray.avi", work / "xray.avi");
  const auto before = testing::snapshot_files(work.path());
  const auto result =
      run_scincus("analyze " + testing::quoted(work / "trial.h5") + " --config " +
                  testing::quoted(config()) + " --out " + testing::quoted(work.path()));
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("trial.h5"), std::string::npos) << result.err;
  EXPECT_EQ(testing::snapshot_files(work.path()), before);
}

TEST_F(AnalyzeEndToEnd, BatchRefusesAFolderOfTheUsersAndATrialFolderInsideItsOwn) {
  TempDir work;
  std::filesystem::create_directories(work / "in");
  std::filesystem::copy_file(report() / "results.h5", work / "in" / "c.h5");
  const auto batch = [&] {
    return run_scincus("batch " + testing::quoted(work / "in") + " --config " +
                       testing::quoted(config()) + " --out " + testing::quoted(work / "out"));
  };
  // A folder of the user's as --out: refused before any trial runs, nothing added to it.
  std::filesystem::create_directories(work / "out");
  testing::write_file(work / "out" / "notes.txt", "the user's notes");
  const auto refused = batch();
  EXPECT_EQ(refused.exit_code, 2) << refused.err;
  EXPECT_EQ(testing::snapshot_files(work / "out"),
            (std::map<std::string, std::string>{{"notes.txt", "the user's notes"}}));
  // A batch folder of scincus's: a trial folder the user made inside it is refused, the others run.
  std::filesystem::remove(work / "out" / "notes.txt");
  ASSERT_EQ(batch().exit_code, 0);
  std::filesystem::copy_file(report() / "results.h5", work / "in" / "a.h5");
  std::filesystem::create_directories(work / "out" / "a");
  testing::write_file(work / "out" / "a" / "figures.svg", "the user's own figure");
  const auto result = batch();
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("out/a"), std::string::npos) << result.err;
  EXPECT_EQ(testing::snapshot_files(work / "out" / "a"),
            (std::map<std::string, std::string>{{"figures.svg", "the user's own figure"}}));
  EXPECT_TRUE(std::filesystem::exists(work / "out" / "c" / "index.html"));
}

TEST_F(AnalyzeEndToEnd, SeparateRecordingsGetTheChecksOfTheirOwnCommands) {
  // A NaN in the EMG CSV is refused as `scincus emg` refuses it (not a silently dropped channel),
  // and a --video that does not exist is refused (not a report without kinematics).
  TempDir work;
  testing::write_file(work / "emg.csv", "time,m1\n0,1\n0.001,nan\n0.002,1\n");
  testing::write_file(work / "meta.toml", "svl_m = 0.08\nfps = 250\npx_per_mm = 5\n");
  const auto emg = run_scincus("emg " + testing::quoted(work / "emg.csv") + " --out " +
                               testing::quoted(work / "e.h5"));
  const auto nan =
      run_scincus("analyze --emg " + testing::quoted(work / "emg.csv") + " --meta " +
                  testing::quoted(work / "meta.toml") + " --out " + testing::quoted(work / "r"));
  EXPECT_EQ(emg.exit_code, 2) << emg.err;
  EXPECT_EQ(nan.exit_code, 2) << nan.err;
  EXPECT_NE(nan.err.find("emg.csv"), std::string::npos) << nan.err;
  const auto video =
      run_scincus("analyze --video " + testing::quoted(work / "missing.avi") + " --meta " +
                  testing::quoted(work / "meta.toml") + " --out " + testing::quoted(work / "r"));
  EXPECT_EQ(video.exit_code, 2) << video.err;
  EXPECT_NE(video.err.find("missing.avi"), std::string::npos) << video.err;
  EXPECT_FALSE(std::filesystem::exists(work / "r"));
  for (const auto& entry : std::filesystem::directory_iterator(work.path())) {
    EXPECT_NE(entry.path().filename().string().front(), '.') << "left behind: " << entry.path();
  }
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
