#pragma once
// Video input: every source a lab hands over, read frame by frame as grey-level images scaled to
// [0, 1] (8-bit / 255, 16-bit / 65535), so detection never depends on the bit depth.
//
// Sources:
//   - a container OpenCV's FFmpeg backend reads (AVI, MP4, MOV, MKV; MJPEG, FFV1, H.264, ...);
//   - a folder of images (PNG, TIFF, BMP, JPEG; 8- or 16-bit, grey or colour), sorted by file name;
//   - a printf pattern such as `frames/%05d.png`, numbered from 0 or 1 without holes;
//   - frames already in memory (a FrameStack: the Python module's numpy arrays), not copied.
// The frame rate of a container is not trusted (lab containers often carry a wrong one): the caller
// passes the capture rate from the command line.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace scincus::tracking {

enum class VideoKind { container, image_folder, image_pattern, memory };

// Frames held by the caller: frames × height × width pixels in C order, grey, 8-bit or 16-bit
// integers or 32-bit floats in [0, 1]. The reader does not copy them; they must outlive it.
struct FrameStack {
  const void* data = nullptr;
  long frames = 0, height = 0, width = 0;
  int depth = CV_8U;  // CV_8U, CV_16U or CV_32F
  std::string name;   // what messages call the source ("frames" when empty)
};

class VideoReader {
 public:
  // Opens the source and reads its first frame; InputError naming the path when the source does
  // not exist, cannot be decoded, or holds no frame.
  explicit VideoReader(const std::filesystem::path& source);
  // InputError naming the field when the stack is empty, its depth is not one of the three, or
  // a float pixel lies outside [0, 1] (its frame and value named).
  explicit VideoReader(const FrameStack& frames);

  VideoKind kind() const { return kind_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int bit_depth() const { return bit_depth_; }  // 8, 16, or 32 for float frames
  // Frames announced by the source (exact for image lists; the container's claim otherwise).
  int frame_count_hint() const { return frame_count_hint_; }
  const std::filesystem::path& source() const { return source_; }

  // Next frame as CV_32F in [0, 1]; false at the end. Throws InputError naming the file (and the
  // frame) when a frame cannot be decoded or its size differs from the first frame's.
  bool read(cv::Mat& frame);
  // Next frame as CV_8U (16-bit sources scaled by 1/257); false at the end.
  bool read_8bit(cv::Mat& frame);
  int frames_read() const { return next_index_; }

 private:
  bool read_raw(cv::Mat& grey);  // grey CV_8U or CV_16U
  void check_size(const cv::Mat& grey, const std::string& where) const;

  std::filesystem::path source_;
  VideoKind kind_ = VideoKind::container;
  std::vector<std::filesystem::path> files_;  // image list, in reading order
  std::unique_ptr<cv::VideoCapture> capture_;
  FrameStack stack_;  // kind_ == memory
  cv::Mat first_;     // the first frame, read at open time and handed out by the first read()
  int width_ = 0, height_ = 0, bit_depth_ = 8;
  int frame_count_hint_ = 0;
  int next_index_ = 0;
};

// The image files a folder or printf pattern names, in reading order (exposed for tests).
std::vector<std::filesystem::path> list_image_folder(const std::filesystem::path& folder);
std::vector<std::filesystem::path> expand_image_pattern(const std::string& pattern);

}  // namespace scincus::tracking
