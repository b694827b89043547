// `scincus track` with a field of view the user gives (--field-polygon, --field-mask), the search
// over the whole frame (--no-field) and the refusals of a bad field. The geometry is the check:
// every tracked point must lie inside the region the test defines, whatever the renderer drew.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/test_support.hpp"

namespace scincus {
namespace {

using testing::quoted;
using testing::run_scincus;

constexpr int kSize = 256;
constexpr double kFieldRight = 130.0;  // the user's field: x ≤ 130 px
const std::string kPolygon = "0 0 130 0 130 256 0 256";

// A binary PGM (P5): non-zero where x < right. Written by hand, so the test needs no image library.
void write_mask(const std::filesystem::path& path, int width, int height, int right) {
  std::ofstream out(path, std::ios::binary);
  out << "P5\n" << width << " " << height << "\n255\n";
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) out.put(x < right ? char(255) : char(0));
  }
}

// The largest x_px of a tracks CSV (frame,marker,x_px,y_px,quality).
double largest_x(const std::filesystem::path& csv) {
  std::istringstream lines(testing::read_file(csv));
  std::string line;
  std::getline(lines, line);  // header
  double largest = -1.0;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() >= 3 && !cells[2].empty()) largest = std::max(largest, std::stod(cells[2]));
  }
  return largest;
}

class TrackField : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    // 10 markers spread over x ≈ 50–210 px: a field of x ≤ 130 holds only some of them.
    video_ok_ = run_scincus("synth xray --out " + quoted(*dir_ / "synth") + " --frames 20 --size " +
                            std::to_string(kSize) + "x" + std::to_string(kSize) + " --seed 4")
                    .exit_code == 0;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  void SetUp() override { ASSERT_TRUE(video_ok_) << "synth xray failed"; }
  static std::string video() { return quoted(*dir_ / "synth" / "xray.avi"); }
  static std::filesystem::path path(const std::string& name) { return *dir_ / name; }
  static std::string track(const std::string& options) {
    return "track " + video() + " --fps 250 --px-per-mm 2 --markers 10 " + options;
  }
  static inline testing::TempDir* dir_ = nullptr;
  static inline bool video_ok_ = false;
};

TEST_F(TrackField, WholeFrameFindsEveryRequestedMarker) {
  const auto result = run_scincus(track("--no-field --json"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["field_of_view"], "none");
  EXPECT_EQ(json["markers"], 10);
  EXPECT_DOUBLE_EQ(json["detected_fraction"].get<double>(), 1.0);
}

TEST_F(TrackField, PolygonLimitsTheSearchAndTheShortfallIsReported) {
  const auto csv = path("polygon.csv");
  const auto result =
      run_scincus(track("--field-polygon '" + kPolygon + "' --json --csv " + quoted(csv)));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["field_of_view"], "user_polygon");
  EXPECT_EQ(json["markers_requested"], 10);
  EXPECT_LT(json["markers"].get<int>(), 10);
  EXPECT_GT(json["markers"].get<int>(), 0);
  EXPECT_TRUE(json["missing"].is_string()) << result.out;
  EXPECT_NE(result.err.find("of the 10 requested markers"), std::string::npos) << result.err;
  // The user's boundary is taken as given (no margin unless asked for).
  EXPECT_LE(largest_x(csv), kFieldRight + 0.5);
  EXPECT_NEAR(json["field_usable_fraction"].get<double>(), (kFieldRight + 1) / kSize, 0.01);

  const auto with_margin = path("polygon_margin.csv");
  ASSERT_EQ(run_scincus(track("--field-polygon '" + kPolygon + "' --field-margin-px 12 --csv " +
                              quoted(with_margin)))
                .exit_code,
            0);
  EXPECT_LE(largest_x(with_margin), kFieldRight - 12 + 0.5);
}

TEST_F(TrackField, MaskImageGivesTheSameRegionAsThePolygon) {
  const auto mask = path("mask.pgm");
  write_mask(mask, kSize, kSize, int(kFieldRight));
  const auto csv = path("mask.csv");
  const auto result =
      run_scincus(track("--field-mask " + quoted(mask) + " --json --csv " + quoted(csv)));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["field_of_view"], "user_mask");
  EXPECT_LT(json["markers"].get<int>(), 10);
  EXPECT_LT(largest_x(csv), kFieldRight);
  const auto polygon =
      nlohmann::json::parse(run_scincus(track("--field-polygon '" + kPolygon + "' --json")).out);
  EXPECT_EQ(json["markers"], polygon["markers"]);
}

TEST_F(TrackField, StrictFailsOnTheShortfallAndWritesNothing) {
  const auto trial = path("strict_trial.h5");
  const auto result =
      run_scincus(track("--field-polygon '" + kPolygon + "' --strict --out " + quoted(trial)));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--strict"), std::string::npos) << result.err;
  EXPECT_FALSE(std::filesystem::exists(trial));
}

TEST_F(TrackField, BadFieldsAreRefusedNamingTheOptionAndTheValue) {
  const auto trial = path("bad_trial.h5");
  const auto polygon = run_scincus(track("--field-polygon '1 2 3' --out " + quoted(trial)));
  EXPECT_EQ(polygon.exit_code, 2);
  EXPECT_NE(polygon.err.find("--field-polygon"), std::string::npos) << polygon.err;
  EXPECT_NE(polygon.err.find("1 2 3"), std::string::npos) << polygon.err;

  const auto small = path("small.pgm");
  write_mask(small, 100, 100, 100);
  const auto size = run_scincus(track("--field-mask " + quoted(small) + " --out " + quoted(trial)));
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("small.pgm"), std::string::npos) << size.err;
  EXPECT_NE(size.err.find("100x100"), std::string::npos) << size.err;

  const auto missing = run_scincus(
      track("--field-mask " + quoted(path("no_such_mask.png")) + " --out " + quoted(trial)));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no_such_mask.png"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(trial));
}

}  // namespace
}  // namespace scincus
