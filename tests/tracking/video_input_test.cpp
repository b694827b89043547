// Video input: image folders (8- and 16-bit, sorted by name), printf patterns, AVI containers, and
// the inputs that must be refused. Reference: frames written here with known pixel values.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"
#include "tracking/video_input.hpp"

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

}  // namespace
}  // namespace scincus::tracking
