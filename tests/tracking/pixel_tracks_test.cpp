// TRACKS.csv round trip and the one pixel → lab conversion (tracking/pixel_tracks.hpp).
#include "tracking/pixel_tracks.hpp"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::TempDir;

PixelTracks example() {
  PixelTracks tracks;
  tracks.method = "centroid";
  tracks.resize(3, 2);
  tracks.x_px << 1.25, 10.5, 2.5, 11.5, 3.75, 12.0;
  tracks.y_px << 100.0, 200.0, 101.0, 201.0, 102.0, 202.0;
  tracks.quality << 0.9f, 0.8f, 0.7f, 0.6f, 0.5f, 0.4f;
  tracks.x_px(1, 1) = tracks.y_px(1, 1) = std::nan("");
  tracks.quality(1, 1) = 0.0f;
  return tracks;
}

TEST(PixelTracks, CsvRoundTrip) {
  TempDir dir;
  const PixelTracks tracks = example();
  write_tracks_csv(dir / "TRACKS.csv", tracks);
  const std::string text = scincus::testing::read_file(dir / "TRACKS.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "frame,marker,x_px,y_px,quality");
  EXPECT_NE(text.find("\n1,1,,,0\n"), std::string::npos) << text;  // empty where missing
  const PixelTracks back = read_tracks_csv(dir / "TRACKS.csv");
  ASSERT_EQ(back.frames(), 3);
  ASSERT_EQ(back.markers(), 2);
  for (int f = 0; f < 3; ++f) {
    for (int m = 0; m < 2; ++m) {
      if (f == 1 && m == 1) {
        EXPECT_TRUE(std::isnan(back.x_px(f, m)));
        EXPECT_FLOAT_EQ(back.quality(f, m), 0.0f);
        continue;
      }
      EXPECT_NEAR(back.x_px(f, m), tracks.x_px(f, m), 1e-4);  // written with 4 decimals
      EXPECT_NEAR(back.y_px(f, m), tracks.y_px(f, m), 1e-4);
      EXPECT_NEAR(back.quality(f, m), tracks.quality(f, m), 1e-4);
    }
  }
}

TEST(PixelTracks, MalformedRowNamesItsLine) {
  TempDir dir;
  const auto path = dir / "TRACKS.csv";
  std::ofstream(path) << "frame,marker,x_px,y_px,quality\n0,0,1,2,1\n0,1,3,x,1\n";
  try {
    read_tracks_csv(path);
    FAIL();
  } catch (const core::InputError& error) {
    EXPECT_EQ(error.field(), "line 3 (y_px)");
    EXPECT_EQ(error.value(), "x");
    EXPECT_NE(std::string(error.what()).find("TRACKS.csv"), std::string::npos);
  }
  std::ofstream(path) << "frame,marker,x_px,y_px,quality\n0,0,1,2,1\n0,0,1,2,1\n";
  EXPECT_THROW(read_tracks_csv(path), core::InputError);  // repeated frame/marker
  std::ofstream(path) << "frame,marker,x,y\n";
  EXPECT_THROW(read_tracks_csv(path), core::InputError);  // wrong header
  std::ofstream(path) << "frame,marker,x_px,y_px,quality\n0,0,1,,1\n";
  EXPECT_THROW(read_tracks_csv(path), core::InputError);  // half a point
}

// Image y runs down, the lab's y up: x_m = x_px / px_per_m, y_m = −y_px / px_per_m.
TEST(PixelTracks, LabFrameConversion) {
  const PixelTracks tracks = example();
  const core::MarkerTracks lab = to_lab_frame(tracks, 250.0, 10000.0);
  EXPECT_DOUBLE_EQ(lab.fps, 250.0);
  EXPECT_DOUBLE_EQ(lab.x_m(0, 0), 1.25e-4);
  EXPECT_DOUBLE_EQ(lab.y_m(0, 0), -0.01);
  EXPECT_FALSE(lab.present(1, 1));
  EXPECT_FLOAT_EQ(lab.quality(0, 1), 0.8f);
  const PixelTracks back = to_pixels(lab, 10000.0);
  EXPECT_DOUBLE_EQ(back.y_px(2, 1), 202.0);
  EXPECT_TRUE(std::isnan(back.x_px(1, 1)));
  EXPECT_THROW(to_lab_frame(tracks, 0.0, 1.0), core::InputError);
  EXPECT_THROW(to_lab_frame(tracks, 1.0, std::nan("")), core::InputError);
}

}  // namespace
}  // namespace scincus::tracking
