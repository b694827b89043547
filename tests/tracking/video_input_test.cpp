// Video input: image folders (8- and 16-bit, sorted by name), printf patterns, AVI containers, and
// frames held in memory, and the inputs that must be refused. Reference: frames written here with
// known pixel values; in-memory frames against the same frames written to and read from PNG files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"
#include "tracking/video_input.hpp"
#include "tracking/video_tracking.hpp"

namespace scincus::tracking {
namespace {

using scincus::testing::TempDir;

cv::Mat constant(int value, int type, int width = 40, int height = 30) {
  return cv::Mat(height, width, type, cv::Scalar(value));
}

TEST(VideoInput, ImageFolderIsReadInNameOrder8Bit) {
  TempDir dir;
  // Written out of order; read back sorted by name.
  cv::imwrite((dir / "f_002.png").string(), constant(30, CV_8U));
  cv::imwrite((dir / "f_000.png").string(), constant(10, CV_8U));
  cv::imwrite((dir / "f_001.png").string(), constant(20, CV_8U));
  std::ofstream(dir / "notes.txt") << "not a frame";
  VideoReader reader(dir.path());
  EXPECT_EQ(reader.kind(), VideoKind::image_folder);
  EXPECT_EQ(reader.frame_count_hint(), 3);
  EXPECT_EQ(reader.width(), 40);
  EXPECT_EQ(reader.height(), 30);
  EXPECT_EQ(reader.bit_depth(), 8);
  cv::Mat frame;
  for (int expected : {10, 20, 30}) {
    ASSERT_TRUE(reader.read(frame));
    EXPECT_EQ(frame.type(), CV_32F);
    EXPECT_NEAR(frame.at<float>(5, 5), expected / 255.0, 1e-7);
  }
  EXPECT_FALSE(reader.read(frame));
}

TEST(VideoInput, SixteenBitTiffAndPngKeepTheirDepth) {
  TempDir dir;
  cv::imwrite((dir / "a.tif").string(), constant(65535, CV_16U));
  cv::imwrite((dir / "b.png").string(), constant(257 * 100, CV_16U));
  VideoReader reader(dir.path());
  EXPECT_EQ(reader.bit_depth(), 16);
  cv::Mat frame;
  ASSERT_TRUE(reader.read(frame));
  EXPECT_NEAR(frame.at<float>(0, 0), 1.0, 1e-7);
  cv::Mat eight;
  ASSERT_TRUE(reader.read_8bit(eight));
  EXPECT_EQ(eight.type(), CV_8U);
  EXPECT_EQ(eight.at<std::uint8_t>(0, 0), 100);
}

TEST(VideoInput, PrintfPatternFromOne) {
  TempDir dir;
  for (int i = 1; i <= 4; ++i) {
    cv::imwrite((dir / cv::format("frame%05d.png", i)).string(), constant(i, CV_8U));
  }
  VideoReader reader((dir / "frame%05d.png").string());
  EXPECT_EQ(reader.kind(), VideoKind::image_pattern);
  EXPECT_EQ(reader.frame_count_hint(), 4);
  cv::Mat frame;
  int count = 0;
  while (reader.read_8bit(frame)) EXPECT_EQ(frame.at<std::uint8_t>(1, 1), ++count);
  EXPECT_EQ(count, 4);
}

TEST(VideoInput, LosslessAviRoundTrip) {
  TempDir dir;
  const auto path = dir / "clip.avi";
  cv::Mat image(48, 64, CV_8U);
  cv::randu(image, 0, 255);
  {
    cv::VideoWriter writer(path.string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('F', 'F', 'V', '1'), 100.0, image.size(), false);
    ASSERT_TRUE(writer.isOpened());
    for (int i = 0; i < 3; ++i) writer.write(image);
  }
  VideoReader reader(path);
  EXPECT_EQ(reader.kind(), VideoKind::container);
  cv::Mat frame;
  int count = 0;
  while (reader.read_8bit(frame)) {
    ++count;
    EXPECT_EQ(cv::norm(frame, image, cv::NORM_INF), 0.0);  // FFV1 is lossless
  }
  EXPECT_EQ(count, 3);
}

TEST(VideoInput, MixedSizesNameTheFile) {
  TempDir dir;
  cv::imwrite((dir / "0.png").string(), constant(1, CV_8U, 40, 30));
  cv::imwrite((dir / "1.png").string(), constant(1, CV_8U, 41, 30));
  VideoReader reader(dir.path());
  cv::Mat frame;
  ASSERT_TRUE(reader.read(frame));
  try {
    reader.read(frame);
    FAIL() << "mixed sizes accepted";
  } catch (const core::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("1.png"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("41x30"), std::string::npos) << error.what();
  }
}

TEST(VideoInput, EmptyAndUnreadableInputsAreRefused) {
  TempDir dir;
  EXPECT_THROW(VideoReader{dir.path()}, core::InputError);  // no images
  std::ofstream(dir / "empty.avi").close();
  EXPECT_THROW(VideoReader{dir / "empty.avi"}, core::InputError);
  std::ofstream(dir / "junk.avi") << "this is not a video at all";
  EXPECT_THROW(VideoReader{dir / "junk.avi"}, core::InputError);
  EXPECT_THROW(VideoReader{dir / "missing.avi"}, core::InputError);
  EXPECT_THROW(VideoReader{(dir / "none%04d.png").string()}, core::InputError);
}

// Frames of two dark Gaussian spots on a sloped background, 16-bit, drawn here.
std::vector<std::uint16_t> drawn_stack(int frames, int height, int width) {
  std::vector<std::uint16_t> pixels(std::size_t(frames * height * width));
  for (int k = 0; k < frames; ++k) {
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        double v = 0.7 + 0.001 * x;
        for (double cx : {20.0 + 0.7 * k, 48.0 + 0.7 * k}) {
          const double cy = 18.0 + 0.3 * k;
          v -= 0.4 * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * 2.0 * 2.0));
        }
        pixels[std::size_t((k * height + y) * width + x)] = std::uint16_t(std::lround(v * 65535));
      }
    }
  }
  return pixels;
}

TEST(VideoInput, FramesInMemoryTrackAsTheSameFramesReadFromFiles) {
  const int frames = 12, height = 40, width = 80;
  const auto pixels = drawn_stack(frames, height, width);
  TempDir dir;
  for (int k = 0; k < frames; ++k) {
    const cv::Mat frame(
        height, width, CV_16U,
        const_cast<std::uint16_t*>(pixels.data()) + std::size_t(k * height * width));
    cv::imwrite((dir / cv::format("f%03d.png", k)).string(), frame);
  }
  VideoTrackingOptions options;
  options.markers = 2;
  options.detection.marker_diameter_px = 5.0;
  options.field.automatic = false;
  VideoReader from_files(dir.path());
  VideoReader in_memory(FrameStack{pixels.data(), frames, height, width, CV_16U, "drawn"});
  EXPECT_EQ(in_memory.kind(), VideoKind::memory);
  EXPECT_EQ(in_memory.frame_count_hint(), frames);
  EXPECT_EQ(in_memory.bit_depth(), 16);
  const auto expected = track_video(from_files, options);
  const auto result = track_video(in_memory, options);
  ASSERT_EQ(result.tracks.frames(), frames);
  ASSERT_EQ(result.tracks.markers(), 2);
  EXPECT_EQ(result.tracks.x_px, expected.tracks.x_px);
  EXPECT_EQ(result.tracks.y_px, expected.tracks.y_px);
  // And the spots were found where they were drawn (the first frame's right spot at x = 48).
  const double right = std::max(result.tracks.x_px(0, 0), result.tracks.x_px(0, 1));
  EXPECT_NEAR(right, 48.0, 0.1);
}

TEST(VideoInput, FramesInMemoryThatCannotBeReadAreRefusedByName) {
  std::vector<float> pixels(2 * 4 * 5, 0.5f);
  pixels[27] = std::numeric_limits<float>::quiet_NaN();  // frame 1, pixel 7
  try {
    VideoReader reader(FrameStack{pixels.data(), 2, 4, 5, CV_32F, "stack"});
    FAIL() << "a NaN pixel was accepted";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 pixel 7"), std::string::npos) << e.what();
  }
  EXPECT_THROW(VideoReader(FrameStack{pixels.data(), 0, 4, 5, CV_32F, "stack"}), core::InputError);
  EXPECT_THROW(VideoReader(FrameStack{pixels.data(), 2, 4, 5, CV_64F, "stack"}), core::InputError);
}

}  // namespace
}  // namespace scincus::tracking
