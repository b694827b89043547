// `scincus wave` through the executable: TRACKS.csv and trial-file inputs, the --json keys the
// issue fixes, and bad input (one-line error naming file/line/value, non-zero exit, no output).
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tracking/synthetic_wave.hpp"
#include "tracking/pixel_tracks.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::run_scincus;
using scincus::testing::TempDir;

constexpr double kPxPerMm = 10.0;

// Synthetic tracks as TRACKS.csv (pixel coordinates, y down), 0.5 px noise.
std::filesystem::path write_csv(const TempDir& dir, testing::SyntheticWave spec) {
  const auto tracks = testing::make_tracks(spec);
  const auto path = dir / "TRACKS.csv";
  write_tracks_csv(path, to_pixels(tracks, kPxPerMm * 1e3));
  return path;
}

TEST(WaveCommand, CsvToJsonAndTrialFile) {
  TempDir dir;
  testing::SyntheticWave spec;
  const auto truth = testing::truth_of(spec);
  const auto csv = write_csv(dir, spec);
  const auto trial = dir / "trial.h5";
  const auto result = run_scincus(
      "wave '" + csv.string() + "' --fps 250 --px-per-mm 10 --json --out '" + trial.string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  for (const char* key :
       {"A_mm", "lambda_mm", "f_hz", "v_w_mm_s", "v_x_mm_s", "eta", "a_over_lambda", "r2",
        "A_mm_se", "lambda_mm_se", "f_hz_se", "v_w_mm_s_se", "v_x_mm_s_se", "eta_se",
        "a_over_lambda_se", "frames", "markers"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json.size(), 17u);  // every WaveParameters field, each Estimate with its SE
  // Constructed truth (tests/tracking/synthetic_wave.hpp); the 1 % / 0.02 criteria.
  EXPECT_NEAR(json["A_mm"].get<double>() / (truth.amplitude_m * 1e3), 1.0, 0.01);
  EXPECT_NEAR(json["lambda_mm"].get<double>() / (truth.lambda_m * 1e3), 1.0, 0.01);
  EXPECT_NEAR(json["f_hz"].get<double>() / truth.f_hz, 1.0, 0.01);
  EXPECT_NEAR(json["eta"].get<double>(), truth.eta, 0.02);
  EXPECT_EQ(json["frames"], 500);
  EXPECT_EQ(json["markers"], 10);

  // The trial file holds the tracks, the kinematics and the curvature.
  {
    const core::Hdf5File file = core::open_trial(trial);
    const auto wave = core::read_wave(file);
    EXPECT_NEAR(wave.f_hz.value, json["f_hz"].get<double>(), 1e-9);
    EXPECT_TRUE(file.exists("/tracking/markers"));
    EXPECT_TRUE(file.exists("/kinematics/curvature"));
    EXPECT_TRUE(file.exists("/kinematics/r2_per_frame"));
  }
  // And `wave` reads it back as its input.
  const auto again = run_scincus("wave '" + trial.string() + "' --json --start-s 0.5");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto second = nlohmann::json::parse(again.out);
  EXPECT_EQ(second["frames"], 375);
  EXPECT_NEAR(second["f_hz"].get<double>() / truth.f_hz, 1.0, 0.01);

  const auto text = run_scincus("wave '" + trial.string() + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("lambda"), std::string::npos);
}

TEST(WaveCommand, MalformedCsvRowNamesTheLine) {
  TempDir dir;
  const auto csv = dir / "TRACKS.csv";
  std::ofstream(csv) << "frame,marker,x_px,y_px,quality\n0,0,1,2,1\n0,1,3,oops,1\n";
  const auto out = dir / "out.h5";
  const auto result = run_scincus("wave '" + csv.string() + "' --fps 250 --px-per-mm 10 --out '" +
                                  out.string() + "'");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(scincus::testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("line 3"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("oops"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(WaveCommand, CsvWithoutScaleIsRefused) {
  TempDir dir;
  const auto csv = write_csv(dir, testing::SyntheticWave{});
  const auto result = run_scincus("wave '" + csv.string() + "' --fps 250");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--px-per-mm"), std::string::npos) << result.err;
}

TEST(WaveCommand, UndeterminedWavelengthRefusesWithoutOutput) {
  TempDir dir;
  testing::SyntheticWave spec;
  spec.xi = 0.25;
  spec.first_s_fraction = 0.0;
  spec.last_s_fraction = 1.0;
  const auto csv = write_csv(dir, spec);
  const auto out = dir / "out.h5";
  const auto result = run_scincus("wave '" + csv.string() + "' --fps 250 --px-per-mm 10 --out '" +
                                  out.string() + "' --json");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(scincus::testing::line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("wavelength"), std::string::npos) << result.err;
  EXPECT_NE(result.err.find("TRACKS.csv"), std::string::npos) << result.err;
  EXPECT_TRUE(result.out.empty());
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(WaveCommand, MissingInputFile) {
  const auto result = run_scincus("wave does_not_exist.h5");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("does_not_exist.h5"), std::string::npos) << result.err;
}

}  // namespace
}  // namespace scincus::tracking
