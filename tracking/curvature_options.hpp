#pragma once
// Settings of the curvature estimate ([curvature] in an analysis configuration, keyword arguments
// of scincus.curvature): one list for the natural spline (tracking/curvature.hpp) and the midline
// estimators (tracking/midline_curvature.hpp).
#include <limits>
#include <string>
#include <vector>

namespace scincus::tracking {

struct CurvatureOptions {
  // Body positions (arc length from the snout, m) where κ is reported. Empty: at the markers.
  std::vector<double> positions_s_m;
  // "auto": graph or angle, chosen per record (choose_representation); "graph", "angle": the
  // midline estimators anchored at the markers' body positions (midline_curvature); "natural":
  // a natural cubic spline of x(s), y(s) (spline_curvature; its κ = 0 end condition biases the
  // crest times by up to ±0.02 cycles, docs/neuromech.md).
  std::string representation = "auto";
  // Natural spline only: weight of the integrated squared second derivative relative to the
  // squared misfit, in units of (mean marker spacing)^3. 0 interpolates.
  double smoothing = 0.0;
  int min_markers = 4;  // frames with fewer markers present give NaN
  // The markers' body positions (arc length from the snout, m), when known (an inextensible body
  // keeps them). Empty: the chord length from marker 0 (then s is measured from marker 0, and
  // chords slightly shorten the arc: an error of −0.05 to −0.08 cycles in phase lags at
  // 0.3–1.1 SVL was traced to leaving them out).
  std::vector<double> marker_positions_s_m;
  // Midline estimators: heading (radians from lab +x to the snout-ward body axis), e.g. the wave
  // fit's. NaN: the circular mean over the record of the direction from the last marker to the
  // first. κ does not depend on the frame in exact arithmetic, but the interpolation error does: a
  // per-frame axis swings with the wave and moved the crest by up to 0.05 cycles at A/λ = 0.35.
  double heading_rad = std::numeric_limits<double>::quiet_NaN();

  template <class V>
  void visit(V& v) {
    v("positions_s_m", positions_s_m, "body positions from the snout, m (empty: the markers)");
    v("representation", representation,
      "auto (graph or angle, the better predictor of left-out markers), graph (lateral offset "
      "against forward position), angle (tangent angle against arc) or natural (natural spline "
      "of x(s), y(s))");
    v("smoothing", smoothing, "natural spline smoothing weight, in units of marker spacing^3");
    v("min_markers", min_markers, "fewest markers a frame needs for a curvature");
    v("marker_positions_s_m", marker_positions_s_m,
      "markers' arc positions from the snout, m (empty: chord length from marker 0)");
    v("heading_rad", heading_rad,
      "heading of the body axis, rad (NaN: the record's mean snout-ward direction)");
  }
};

// InputError naming the field: min_markers < 3, smoothing negative or set for a representation
// other than natural, an unknown representation, or (markers ≥ 0) marker_positions_s_m not one per
// marker and increasing.
void validate(const CurvatureOptions& options, int markers = -1);

}  // namespace scincus::tracking
