#pragma once
// The field of view as tracking leaves it for others: in the trial file (what `track --out` and
// `analyze` store) and as an image a reader of the report can check by eye.
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "core/hdf5_file.hpp"
#include "tracking/field_of_view.hpp"

namespace scincus::tracking {

// /tracking/field_of_view/boundary_px (vertices × 2, px, before the margin) and the attributes
// kind, margin_px, usable_fraction and, for an ellipse, its centre, semi-axes and angle.
void write_field_of_view(core::Hdf5File& file, const FieldOfView& field);

// A PNG of `frame` (any depth, one channel; stretched to its 1st-99th percentile) with the field's
// boundary (orange), the edge of the usable region inside the margin (green) and `markers_px`
// (red circles): where markers were searched for, and what was found there.
void write_field_of_view_image(const std::filesystem::path& png, const cv::Mat& frame,
                               const FieldOfView& field,
                               const std::vector<cv::Point2d>& markers_px);

}  // namespace scincus::tracking
