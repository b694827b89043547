// `scincus synth xray` and `scincus track` through the executable: the files, the CSV and JSON
// surface, accuracy against the renderer's truth (constructed ground truth), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/trial_file.hpp"
#include "tests/support/test_support.hpp"
#include "tracking/pixel_tracks.hpp"
#include "tracking/video_input.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::line_count;
using scincus::testing::run_scincus;
using scincus::testing::TempDir;

using scincus::testing::quoted;

// One small synthetic trial shared by the tests of this file (rendered once).
class TrackCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto result = run_scincus("synth xray --out " + quoted(dir_->path()) +
                                    " --seed 3 --frames 80 --size 256x224 --markers 6"
                                    " --frequency 3 --cnr 6");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    truth_ = nlohmann::json::parse(scincus::testing::read_file(dir_->path() / "truth.json"));
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string px_per_mm() { return std::to_string(truth_["px_per_mm"].get<double>()); }
  static TempDir* dir_;
  static nlohmann::json truth_;
};
TempDir* TrackCommand::dir_ = nullptr;
nlohmann::json TrackCommand::truth_;

TEST_F(TrackCommand, SynthWritesVideoTrialAndTruth) {
  ASSERT_TRUE(std::filesystem::exists(dir_->path() / "xray.avi"));
  VideoReader reader(dir_->path() / "xray.avi");
  EXPECT_EQ(reader.width(), 256);
  EXPECT_EQ(reader.height(), 224);
  EXPECT_EQ(truth_["frames"], 80);
  EXPECT_EQ(truth_["markers_px"].size(), 80u);
  EXPECT_EQ(truth_["markers_px"][0].size(), 6u);
  const auto trial = core::open_trial(dir_->path() / "trial.h5");
  EXPECT_NEAR(core::read_xray(trial).fps, 250.0, 0);
  EXPECT_EQ(core::read_xray(trial).frame_count, 80);
  std::vector<std::uint64_t> dims;
  trial.read_doubles("/truth/markers", 3, &dims);
  EXPECT_EQ(dims, (std::vector<std::uint64_t>{80, 6, 2}));
  EXPECT_NEAR(*trial.read_double_attribute("/truth", "f_hz"), 3.0, 0);
  EXPECT_NEAR(*trial.read_double_attribute("/truth", "eta"), 0.5, 0);
  // No temporaries left beside the outputs: the three files and the folder's manifest.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir_->path()))
    ++files;
  EXPECT_EQ(files, 4);
  EXPECT_TRUE(std::filesystem::exists(dir_->path() / ".scincus-manifest"));
}

TEST_F(TrackCommand, SameSeedRendersTheSameVideo) {
  TempDir again;
  ASSERT_EQ(run_scincus("synth xray --out " + quoted(again.path()) +
                        " --seed 3 --frames 80 --size 256x224 --markers 6 --frequency 3 --cnr 6")
                .exit_code,
            0);
  VideoReader a(dir_->path() / "xray.avi"), b(again.path() / "xray.avi");
  cv::Mat fa, fb;
  int frames = 0;
  while (a.read_8bit(fa)) {
    ASSERT_TRUE(b.read_8bit(fb));
    ASSERT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0) << "frame " << frames;
    ++frames;
  }
  EXPECT_EQ(frames, 80);
  EXPECT_EQ(scincus::testing::read_file(dir_->path() / "truth.json"),
            scincus::testing::read_file(again.path() / "truth.json"));
}

TEST_F(TrackCommand, TracksEveryMarkerSnoutToTailWithinAFewTenthsOfAPixel) {
  TempDir out;
  const auto csv = out / "TRACKS.csv";
  const auto trial = out / "trial.h5";
  for (const std::string method : {"centroid", "gaussian"}) {
    const auto result =
        run_scincus("track " + quoted(dir_->path() / "xray.avi") + " --fps 250 --px-per-mm " +
                    px_per_mm() + " --markers 6 --method " + method + " --csv " + quoted(csv) +
                    " --out " + quoted(trial) + " --json");
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const auto json = nlohmann::json::parse(result.out);
    EXPECT_EQ(json["frames"], 80);
    EXPECT_EQ(json["markers"], 6);
    EXPECT_EQ(json["identity_breaks"], 0);
    EXPECT_GE(json["detected_fraction"].get<double>(), 0.99);
    std::ifstream stream(csv);
    std::string header;
    std::getline(stream, header);
    EXPECT_EQ(header, "frame,marker,x_px,y_px,quality");
    const PixelTracks tracks = read_tracks_csv(csv);
    ASSERT_EQ(tracks.frames(), 80);
    ASSERT_EQ(tracks.markers(), 6);
    // Each tracked marker j against the truth of marker j: identity and order at once.
    // CNR 6: the bound is ≈ 0.13 px on a flat field; the static grain texture and the narrow tail
    // add a bias of a few tenths (measured ≈ 0.37 px RMS at CNR 5, 512²); 0.6 px still catches
    // any swap (markers ≥ 15 px apart) and gross bias.
    double sum2 = 0;
    int count = 0;
    for (int k = 0; k < 80; ++k) {
      for (int j = 0; j < 6; ++j) {
        if (!std::isfinite(tracks.x_px(k, j))) continue;
        const double dx = tracks.x_px(k, j) - truth_["markers_px"][k][j][0].get<double>();
        const double dy = tracks.y_px(k, j) - truth_["markers_px"][k][j][1].get<double>();
        sum2 += dx * dx + dy * dy;
        ++count;
      }
    }
    EXPECT_LT(std::sqrt(sum2 / count), 0.6) << method;
    const auto file = core::open_trial(trial);
    const auto lab = core::read_tracks(file);
    EXPECT_EQ(lab.frames(), 80);
    EXPECT_EQ(lab.method, method);
    // Lab frame: marker 0 (snout) ahead in x on average, the truth's lab positions kept (/truth
    // survives because --out adds to an existing trial only when asked; here it is a new file).
    EXPECT_GT(lab.x_m.col(0).mean(), lab.x_m.col(5).mean());
  }
}

TEST_F(TrackCommand, AddsTrackingToTheSyntheticTrialKeepingTruth) {
  TempDir out;
  const auto trial = out / "trial.h5";
  std::filesystem::copy_file(dir_->path() / "trial.h5", trial);
  const auto result =
      run_scincus("track " + quoted(dir_->path() / "xray.avi") + " --fps 250 --px-per-mm " +
                  px_per_mm() + " --markers 6 --out " + quoted(trial));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto file = core::open_trial(trial);
  EXPECT_TRUE(file.exists("/truth/markers"));
  EXPECT_TRUE(file.exists("/tracking/markers"));
  EXPECT_EQ(core::read_tracks(file).markers(), 6);
}

TEST_F(TrackCommand, SeedCsvStartsTheTracksInItsOrder) {
  // Seeds: frame 0 of a TRACKS.csv, here the truth's frame 0 in reverse body order; the tracks
  // must keep that order (marker j on truth marker 5 − j) in every frame.
  TempDir out;
  PixelTracks seeds;
  seeds.resize(1, 6);
  for (int j = 0; j < 6; ++j) {
    seeds.x_px(0, j) = truth_["markers_px"][0][5 - j][0].get<double>();
    seeds.y_px(0, j) = truth_["markers_px"][0][5 - j][1].get<double>();
  }
  write_tracks_csv(out / "seeds.csv", seeds);
  const auto csv = out / "TRACKS.csv";
  const auto result = run_scincus("track " + quoted(dir_->path() / "xray.avi") +
                                  " --fps 250 --px-per-mm " + px_per_mm() + " --seed-csv " +
                                  quoted(out / "seeds.csv") + " --csv " + quoted(csv) + " --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(nlohmann::json::parse(result.out)["markers"], 6);
  const PixelTracks tracks = read_tracks_csv(csv);
  ASSERT_EQ(tracks.frames(), 80);
  for (int k : {0, 40, 79}) {
    for (int j = 0; j < 6; ++j) {
      const double dx = tracks.x_px(k, j) - truth_["markers_px"][k][5 - j][0].get<double>();
      const double dy = tracks.y_px(k, j) - truth_["markers_px"][k][5 - j][1].get<double>();
      EXPECT_LT(std::hypot(dx, dy), 2.0) << "frame " << k << " marker " << j;
    }
  }
  // A seed file missing a marker's frame-0 position is refused without output.
  seeds.x_px(0, 2) = std::nan("");
  write_tracks_csv(out / "bad_seeds.csv", seeds);
  const auto bad = run_scincus("track " + quoted(dir_->path() / "xray.avi") +
                               " --fps 250 --px-per-mm 3 --seed-csv " +
                               quoted(out / "bad_seeds.csv") + " --csv " + quoted(out / "x.csv"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("marker 2"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(out / "x.csv"));
}

TEST(TrackCommandErrors, EmptyOrUnreadableVideoFailsWithoutOutput) {
  TempDir dir;
  std::ofstream(dir / "empty.avi").close();
  std::ofstream(dir / "junk.avi") << "not a video";
  for (const char* name : {"empty.avi", "junk.avi", "missing.avi"}) {
    const auto result =
        run_scincus("track " + quoted(dir / name) + " --fps 250 --px-per-mm 2 --csv " +
                    quoted(dir / "t.csv") + " --out " + quoted(dir / "t.h5"));
    EXPECT_EQ(result.exit_code, 2) << name;
    EXPECT_EQ(line_count(result.err), 1) << result.err;
    EXPECT_NE(result.err.find(name), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "t.h5"));
  }
}

TEST(TrackCommandErrors, ImageFolderWithMixedSizesNamesTheOddFile) {
  TempDir dir;
  std::filesystem::create_directories(dir / "frames");
  cv::imwrite((dir / "frames" / "000.png").string(), cv::Mat(64, 64, CV_8U, cv::Scalar(120)));
  cv::imwrite((dir / "frames" / "001.png").string(), cv::Mat(64, 64, CV_8U, cv::Scalar(120)));
  cv::imwrite((dir / "frames" / "002.png").string(), cv::Mat(60, 64, CV_8U, cv::Scalar(120)));
  const auto result = run_scincus("track " + quoted(dir / "frames") + " --fps 100 --px-per-mm 1" +
                                  " --markers 1 --csv " + quoted(dir / "t.csv"));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(line_count(result.err), 1) << result.err;
  EXPECT_NE(result.err.find("002.png"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "t.csv"));
}

TEST_F(TrackCommand, MoreMarkersThanVisibleIsReportedAndAnErrorWithStrict) {
  // Six markers rendered, 14 asked for: the shortfall is reported (never filled with clutter);
  // with --strict it is a one-line error and nothing is written.
  TempDir out;
  const std::string base = "track " + quoted(dir_->path() / "xray.avi") +
                           " --fps 250 --px-per-mm " + px_per_mm() + " --markers 14 --csv ";
  const auto warned = run_scincus(base + quoted(out / "t.csv") + " --json");
  ASSERT_EQ(warned.exit_code, 0) << warned.err;
  const auto json = nlohmann::json::parse(warned.out);
  EXPECT_EQ(json["markers_requested"], 14);
  EXPECT_LT(json["markers"].get<int>(), 14);
  EXPECT_LT(json["detected_fraction"].get<double>(), 1.0);
  EXPECT_TRUE(json["missing"].is_string());
  EXPECT_NE(warned.err.find("of the 14 requested markers"), std::string::npos) << warned.err;
  const auto strict = run_scincus(base + quoted(out / "s.csv") + " --strict");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(line_count(strict.err), 1) << strict.err;
  EXPECT_NE(strict.err.find("--strict"), std::string::npos) << strict.err;
  EXPECT_NE(strict.err.find("14"), std::string::npos) << strict.err;
  EXPECT_FALSE(std::filesystem::exists(out / "s.csv"));
}

TEST(TrackCommandErrors, BadFlagsAreRefused) {
  TempDir dir;
  EXPECT_EQ(run_scincus("synth xray --out " + quoted(dir / "x") + " --size 12by12").exit_code, 2);
  EXPECT_EQ(run_scincus("synth xray --out " + quoted(dir / "x") + " --frequency 300").exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x" / "xray.avi"));
  EXPECT_EQ(run_scincus("track " + quoted(dir.path()) + " --fps 0 --px-per-mm 1").exit_code, 2);
  EXPECT_EQ(run_scincus("track " + quoted(dir.path()) + " --fps 10 --px-per-mm 1 --method blob")
                .exit_code,
            2);
}

}  // namespace
}  // namespace scincus::tracking
