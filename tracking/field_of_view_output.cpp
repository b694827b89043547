#include "tracking/field_of_view_output.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/output_error.hpp"
#include "core/trial_file.hpp"

namespace scincus::tracking {

void write_field_of_view(core::Hdf5File& file, const FieldOfView& field) {
  const std::string group = std::string(core::trial_paths::kTracking) + "/field_of_view";
  core::RowMatrix boundary(Eigen::Index(field.boundary_px.size()), 2);
  for (std::size_t i = 0; i < field.boundary_px.size(); ++i) {
    boundary(Eigen::Index(i), 0) = field.boundary_px[i].x;
    boundary(Eigen::Index(i), 1) = field.boundary_px[i].y;
  }
  core::write_matrix(file, group + "/boundary_px", boundary, "px");
  file.write_attribute(group, "kind", std::string(to_string(field.kind)));
  file.write_attribute(group, "margin_px", field.margin_px);
  file.write_attribute(group, "usable_fraction", field.usable_fraction());
  if (field.kind == FieldKind::ellipse) {
    file.write_attribute(group, "centre_x_px", field.centre_x_px);
    file.write_attribute(group, "centre_y_px", field.centre_y_px);
    file.write_attribute(group, "semi_axis_a_px", field.semi_axis_a_px);
    file.write_attribute(group, "semi_axis_b_px", field.semi_axis_b_px);
    file.write_attribute(group, "angle_deg", field.angle_deg);
  }
}

namespace {

// The frame as 8-bit grey, its 1st–99th percentile stretched over 0–255 (x-ray frames use a
// narrow band of the range; a plain conversion shows a flat grey).
cv::Mat stretched(const cv::Mat& frame) {
  cv::Mat values;
  frame.convertTo(values, CV_32F);
  std::vector<float> sorted(values.begin<float>(), values.end<float>());
  if (sorted.empty()) return cv::Mat();
  const auto at = [&](double q) {
    const auto k = std::size_t(q * double(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(k), sorted.end());
    return sorted[k];
  };
  const float low = at(0.01), high = at(0.99);
  cv::Mat grey;
  values.convertTo(grey, CV_8U, 255.0 / std::max(1e-6f, high - low),
                   -255.0 * low / std::max(1e-6f, high - low));
  return grey;
}

}  // namespace

void write_field_of_view_image(const std::filesystem::path& png, const cv::Mat& frame,
                               const FieldOfView& field,
                               const std::vector<cv::Point2d>& markers_px) {
  if (frame.empty() || frame.channels() != 1) {
    throw core::InputError(png.string(), "frame", frame.empty() ? "empty" : "several channels",
                           "one grey frame");
  }
  cv::Mat image;
  cv::cvtColor(stretched(frame), image, cv::COLOR_GRAY2BGR);
  // Lines a pixel wide at 512 px, wider on larger frames (drawn at the frame's own scale).
  const int width = std::max(1, int(std::lround(std::max(frame.cols, frame.rows) / 512.0)));
  std::vector<cv::Point> boundary;
  for (const auto& p : field.boundary_px)
    boundary.emplace_back(int(std::lround(p.x)), int(std::lround(p.y)));
  if (boundary.size() >= 3) {
    cv::polylines(image, boundary, true, cv::Scalar(0, 140, 255), width, cv::LINE_AA);
  }
  if (!field.usable.empty()) {
    std::vector<std::vector<cv::Point>> edges;
    cv::findContours(field.usable.clone(), edges, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(image, edges, -1, cv::Scalar(60, 180, 60), width, cv::LINE_AA);
  }
  for (const auto& m : markers_px) {
    if (!std::isfinite(m.x) || !std::isfinite(m.y)) continue;
    cv::circle(image, cv::Point(int(std::lround(m.x)), int(std::lround(m.y))), 4 * width,
               cv::Scalar(40, 40, 220), width, cv::LINE_AA);
  }
  if (!cv::imwrite(png.string(), image)) {
    throw core::OutputError(png.string(), "the image could not be written");
  }
}

}  // namespace scincus::tracking
