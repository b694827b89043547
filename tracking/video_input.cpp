#include "tracking/video_input.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"

namespace scincus::tracking {
namespace {

namespace fs = std::filesystem;

bool is_image_extension(const fs::path& path) {
  static const std::set<std::string> kExtensions = {".png", ".tif",  ".tiff", ".bmp",
                                                    ".jpg", ".jpeg", ".pgm",  ".ppm"};
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return kExtensions.count(ext) > 0;
}

// Any number of channels and 8/16-bit depth to one grey channel of the same depth.
cv::Mat to_grey(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  } else {
    cv::extractChannel(image, grey, 0);
  }
  return grey;
}

cv::Mat normalize_depth(const cv::Mat& grey, const std::string& file, const std::string& where) {
  if (grey.depth() == CV_8U || grey.depth() == CV_16U) return grey;
  if (grey.depth() == CV_8S || grey.depth() == CV_16S) {
    cv::Mat converted;
    grey.convertTo(converted, grey.depth() == CV_8S ? CV_8U : CV_16U);
    return converted;
  }
  throw core::InputError(file, where, "pixel depth " + std::to_string(grey.depth()),
                         "8- or 16-bit integer pixels");
}

}  // namespace

std::vector<fs::path> list_image_folder(const fs::path& folder) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && is_image_extension(entry.path())) files.push_back(entry.path());
  }
  if (ec) throw core::InputError(folder.string(), "folder", ec.message(), "a readable folder");
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return files;
}

std::vector<fs::path> expand_image_pattern(const std::string& pattern) {
  // One integer conversion %d, %5d or %05d; anything else is not a frame pattern. (Parsed by
  // hand: <regex> draws false -Wmaybe-uninitialized warnings from GCC 12 at -O1.)
  std::size_t start = std::string::npos, end = 0;
  bool zero_pad = false;
  int width = 0;
  for (std::size_t at = pattern.find('%'); at != std::string::npos;
       at = pattern.find('%', at + 1)) {
    std::size_t k = at + 1;
    const bool zero = k < pattern.size() && pattern[k] == '0';
    if (zero) ++k;
    const std::size_t digits = k;
    while (k < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[k]))) ++k;
    if (k < pattern.size() && pattern[k] == 'd') {
      start = at;
      end = k + 1;
      zero_pad = zero;
      width = k > digits ? std::stoi(pattern.substr(digits, k - digits)) : 0;
      break;
    }
  }
  if (start == std::string::npos) {
    throw core::InputError(pattern, "pattern", pattern, "a printf pattern such as frames/%05d.png");
  }
  const std::string prefix = pattern.substr(0, start);
  const std::string suffix = pattern.substr(end);
  if (suffix.find('%') != std::string::npos || prefix.find('%') != std::string::npos) {
    throw core::InputError(pattern, "pattern", pattern, "exactly one %d conversion");
  }
  auto name = [&](int index) {
    std::string number = std::to_string(index);
    if (int(number.size()) < width)
      number.insert(0, size_t(width) - number.size(), zero_pad ? '0' : ' ');
    return fs::path(prefix + number + suffix);
  };
  std::vector<fs::path> files;
  const int first = fs::exists(name(0)) ? 0 : 1;
  for (int index = first; fs::exists(name(index)); ++index) files.push_back(name(index));
  return files;
}

VideoReader::VideoReader(const fs::path& source) : source_(source) {
  const std::string text = source.string();
  if (text.find('%') != std::string::npos && !fs::exists(source)) {
    kind_ = VideoKind::image_pattern;
    files_ = expand_image_pattern(text);
    if (files_.empty()) {
      throw core::InputError(text, "pattern", text, "image files numbered from 0 or 1");
    }
  } else if (fs::is_directory(source)) {
    kind_ = VideoKind::image_folder;
    files_ = list_image_folder(source);
    if (files_.empty()) {
      throw core::InputError(text, "folder", "no image files",
                             "PNG, TIFF, BMP or JPEG frames sorted by name");
    }
  } else if (fs::is_regular_file(source)) {
    kind_ = VideoKind::container;
    if (fs::file_size(source) == 0) {
      throw core::InputError(text, "video", "empty file", "a video OpenCV can decode");
    }
    capture_ = std::make_unique<cv::VideoCapture>();
    // FFmpeg only: the other backends (GStreamer, image sequences) print their own errors on a
    // file they cannot read, and FFmpeg reads every container labs use.
    if (!capture_->open(text, cv::CAP_FFMPEG)) {
      throw core::InputError(text, "video", "cannot be opened", "a video OpenCV can decode");
    }
    frame_count_hint_ = std::max(0, int(capture_->get(cv::CAP_PROP_FRAME_COUNT)));
  } else {
    throw core::InputError(text, "input", "not found", "a video file, image folder or pattern");
  }
  if (!files_.empty()) frame_count_hint_ = int(files_.size());

  cv::Mat grey;
  if (!read_raw(grey)) {
    throw core::InputError(text, "video", "no frames", "at least one decodable frame");
  }
  width_ = grey.cols;
  height_ = grey.rows;
  bit_depth_ = grey.depth() == CV_16U ? 16 : 8;
  first_ = grey;
  next_index_ = 0;
}

VideoReader::VideoReader(const FrameStack& frames)
    : source_(frames.name.empty() ? "frames" : frames.name),
      kind_(VideoKind::memory),
      stack_(frames) {
  const std::string name = source_.string();
  if (frames.data == nullptr || frames.frames < 1 || frames.height < 1 || frames.width < 1) {
    throw core::InputError(name, "shape",
                           fmt::format("{} x {} x {}", frames.frames, frames.height, frames.width),
                           "frames x height x width, each at least 1");
  }
  if (frames.height > std::numeric_limits<int>::max() ||
      frames.width > std::numeric_limits<int>::max() ||
      frames.frames > std::numeric_limits<int>::max()) {
    throw core::InputError(name, "shape",
                           fmt::format("{} x {} x {}", frames.frames, frames.height, frames.width),
                           "each dimension below 2^31");
  }
  if (frames.depth != CV_8U && frames.depth != CV_16U && frames.depth != CV_32F) {
    throw core::InputError(name, "pixel type", std::to_string(frames.depth),
                           "8- or 16-bit unsigned integers, or 32-bit floats in [0, 1]");
  }
  if (frames.depth == CV_32F) {
    // Detection assumes [0, 1] (as the integer sources are scaled); NaN is refused too.
    const auto* pixels = static_cast<const float*>(frames.data);
    const long per_frame = frames.height * frames.width;
    for (long i = 0; i < frames.frames * per_frame; ++i) {
      if (!(pixels[i] >= 0.0f && pixels[i] <= 1.0f)) {
        throw core::InputError(name, fmt::format("frame {} pixel {}", i / per_frame, i % per_frame),
                               core::format_value(double(pixels[i])), "from 0 to 1");
      }
    }
  }
  width_ = int(frames.width);
  height_ = int(frames.height);
  bit_depth_ = frames.depth == CV_8U ? 8 : frames.depth == CV_16U ? 16 : 32;
  frame_count_hint_ = int(frames.frames);
}

bool VideoReader::read_raw(cv::Mat& grey) {
  if (!first_.empty()) {
    grey = first_;
    first_.release();
    ++next_index_;
    return true;
  }
  if (kind_ == VideoKind::memory) {
    if (next_index_ >= frame_count_hint_) return false;
    const std::size_t pixel_bytes = stack_.depth == CV_8U ? 1 : stack_.depth == CV_16U ? 2 : 4;
    const auto* base =
        static_cast<const unsigned char*>(stack_.data) +
        std::size_t(next_index_) * std::size_t(height_) * std::size_t(width_) * pixel_bytes;
    // A header over the caller's pixels: read() converts into its own frame, so nothing is
    // written through it.
    grey = cv::Mat(height_, width_, CV_MAKETYPE(stack_.depth, 1), const_cast<unsigned char*>(base));
    ++next_index_;
    return true;
  }
  if (capture_) {
    cv::Mat image;
    if (!capture_->read(image) || image.empty()) return false;
    grey = normalize_depth(to_grey(image), source_.string(), fmt::format("frame {}", next_index_));
  } else {
    if (next_index_ >= int(files_.size())) return false;
    const fs::path& file = files_[size_t(next_index_)];
    cv::Mat image = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
    if (image.empty()) {
      throw core::InputError(file.string(), "image", "cannot be decoded",
                             "a PNG, TIFF, BMP or JPEG image");
    }
    grey = normalize_depth(to_grey(image), file.string(), "image");
  }
  if (width_ > 0) {
    check_size(grey, capture_ ? fmt::format("frame {}", next_index_) : "image size");
  }
  ++next_index_;
  return true;
}

void VideoReader::check_size(const cv::Mat& grey, const std::string& where) const {
  if (grey.cols == width_ && grey.rows == height_) return;
  const std::string file = capture_ ? source_.string() : files_[size_t(next_index_)].string();
  throw core::InputError(file, where, fmt::format("{}x{}", grey.cols, grey.rows),
                         fmt::format("{}x{} like the first frame", width_, height_));
}

bool VideoReader::read(cv::Mat& frame) {
  cv::Mat grey;
  if (!read_raw(grey)) return false;
  if (grey.depth() == CV_32F) {
    grey.copyTo(frame);
  } else {
    grey.convertTo(frame, CV_32F, grey.depth() == CV_16U ? 1.0 / 65535.0 : 1.0 / 255.0);
  }
  return true;
}

bool VideoReader::read_8bit(cv::Mat& frame) {
  cv::Mat grey;
  if (!read_raw(grey)) return false;
  if (grey.depth() == CV_16U) {
    grey.convertTo(frame, CV_8U, 1.0 / 257.0);
  } else if (grey.depth() == CV_32F) {
    grey.convertTo(frame, CV_8U, 255.0);
  } else {
    frame = grey;
  }
  return true;
}

}  // namespace scincus::tracking
