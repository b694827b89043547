#pragma once
// Checks that a rendered figure is a real, non-blank image: the PNG decodes (OpenCV) and its pixels
// vary; the SVG is an <svg> document with drawn elements.
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/test_support.hpp"

namespace scincus::report::testing {

// Standard deviation of the grey levels of a PNG; negative when it does not decode.
inline double png_grey_sd(const std::filesystem::path& path) {
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
  if (image.empty()) return -1.0;
  cv::Scalar mean, sd;
  cv::meanStdDev(image, mean, sd);
  return sd[0];
}

inline bool png_signature(const std::filesystem::path& path) {
  const std::string bytes = scincus::testing::read_file(path);
  return bytes.size() > 64 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         bytes.find("IDAT") != std::string::npos;
}

// Number of drawn elements (path, polyline, rect, text...) in an SVG document; −1 if not SVG.
inline int svg_elements(const std::filesystem::path& path) {
  const std::string text = scincus::testing::read_file(path);
  if (text.find("<svg") == std::string::npos || text.find("</svg>") == std::string::npos) return -1;
  int count = 0;
  for (const char* tag : {"<path", "<polyline", "<rect", "<text", "<image", "<polygon"}) {
    for (auto pos = text.find(tag); pos != std::string::npos; pos = text.find(tag, pos + 1))
      ++count;
  }
  return count;
}

}  // namespace scincus::report::testing
