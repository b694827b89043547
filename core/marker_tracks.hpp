#pragma once
// Marker tracks: positions of every marker in every frame, marker 0 the most snout-ward, in the lab
// frame (m; x forward, y to the animal's left). A missing detection is NaN in both coordinates.
#include <cmath>
#include <string>

#include "core/matrix.hpp"

namespace scincus::core {

struct MarkerTracks {
  RowMatrix x_m;         // frames × markers
  RowMatrix y_m;         // frames × markers
  RowMatrixF quality;    // frames × markers, detection score in [0, 1]; 0 where missing
  double fps = 0.0;
  double time_offset_s = 0.0;  // time of frame 0 on the trial clock
  std::string method;          // how the points were found: "centroid", "gaussian", "xmalab", ...

  int frames() const { return int(x_m.rows()); }
  int markers() const { return int(x_m.cols()); }
  bool present(int frame, int marker) const {
    return std::isfinite(x_m(frame, marker)) && std::isfinite(y_m(frame, marker));
  }
  double time_s(int frame) const { return time_offset_s + frame / fps; }
  void resize(int frame_count, int marker_count);
};

inline void MarkerTracks::resize(int frame_count, int marker_count) {
  const double nan = std::nan("");
  x_m = RowMatrix::Constant(frame_count, marker_count, nan);
  y_m = RowMatrix::Constant(frame_count, marker_count, nan);
  quality = RowMatrixF::Zero(frame_count, marker_count);
}

}  // namespace scincus::core
