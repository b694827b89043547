#pragma once
// Curvature κ(s,t) of the midline through tracked markers, built for timing the maximal convexity
// (the reference event of every phase lag).
//
// Per frame, the markers are rotated into a heading frame (+X toward the snout, +Y to the animal's
// left) and the lateral offset Y is interpolated against the forward position X by a not-a-knot
// cubic spline. Body positions are anchored at the markers' known body positions: a position s
// between markers i and i+1 lies at the fraction (s − s_i)/(s_{i+1} − s_i) of the spline's arc
// between them. κ = Y''/(1 + Y'²)^{3/2}.
//
// Why not a parametric natural spline x(s), y(s): its end condition (κ = 0 at the first and last
// marker) is wrong for an undulating body, and the error it makes at the ends reaches the interior
// with a phase that changes over the cycle, so the time of maximal convexity at an electrode
// carried a fixed bias of up to ±0.016 cycles with 10 exact markers. The not-a-knot end condition
// is exact for a cubic, so the end error is that of the interpolation itself (docs/neuromech.md,
// "Convexity timing").
//
// A frame whose markers do not advance monotonically along X (a body folded back on itself past
// 90° from the heading) falls back to the parametric not-a-knot spline x(s), y(s) over the anchored
// body positions, which needs no heading.
//
// Sign (docs/DESIGN.md §3, core::kCurvatureSign): κ > 0 where the body is concave on the left;
// walking from the tail toward the snout a left turn is positive (core::BodyWave::curvature's).
#include <limits>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "core/marker_tracks.hpp"

namespace scincus::neuromech {

struct MidlineCurvatureOptions {
  // Body positions (arc length from the snout, m) where κ is reported. Empty: at the markers.
  std::vector<double> positions_s_m;
  // The markers' body positions (arc length from the snout, m), one per marker, increasing. Empty:
  // the mean chord length from marker 0 (then s is measured from marker 0, and chords slightly
  // shorten the arc: an error of −0.05 to −0.08 cycles in phase lags at 0.3–1.1 SVL was traced to
  // leaving them out).
  std::vector<double> marker_positions_s_m;
  // Heading (radians from lab +x to the snout-ward body axis), e.g. the wave fit's. NaN: the
  // circular mean over the record of the direction from the last marker to the first. κ does not
  // depend on the frame in exact arithmetic, but the interpolation error does: a per-frame axis
  // swings with the wave and moved the crest by up to 0.05 cycles at A/λ = 0.35.
  double heading_rad = std::numeric_limits<double>::quiet_NaN();
  int min_markers = 4;  // frames with fewer markers present give NaN
  // "graph": Y(X) in the heading frame (above), for a midline that is a wave in the forward
  // position (a sine in x: core::BodyWave, a sandfish). "angle": the integral of the headward
  // tangent angle Φ(s) = ∫θ ds through the chord angles, κ = −Φ''(s), for a midline that is a wave
  // in arc length (a serpenoid: a snake, a uniform arc-length wave), whose graph in X is far from
  // a sine once A/λ ≳ 0.15. Each form's error on the other family: docs/neuromech.md.
  // "auto": the form that better predicts markers left out of the record (choose_representation).
  std::string representation = "auto";

  template <class V>
  void visit(V& v) {
    v("positions_s_m", positions_s_m, "body positions from the snout, m (empty: the markers)");
    v("marker_positions_s_m", marker_positions_s_m,
      "markers' arc positions from the snout, m (empty: chord length from marker 0)");
    v("heading_rad", heading_rad, "heading of the body axis, rad (NaN: per-frame principal axis)");
    v("min_markers", min_markers, "fewest markers a frame needs for a curvature");
    v("representation", representation,
      "auto (the better predictor of left-out markers), graph (lateral offset against forward "
      "position) or angle (tangent angle against arc)");
  }
};

// Which representation describes a record's midline better, by leave-one-out cross-validation:
// in up to 100 frames spread over the record, each interior marker is left out in turn and its
// position predicted from the others by each form (the graph at the marker's arc fraction between
// its neighbours; the angle form's tangent integrated from both neighbours). The form with the
// smaller RMS prediction error wins; "graph" (the sandfish's) when no frame has enough markers.
// Both errors include the tracking noise, which is the same for both forms.
struct RepresentationChoice {
  std::string representation = "graph";
  double graph_rms_m = std::numeric_limits<double>::quiet_NaN();
  double angle_rms_m = std::numeric_limits<double>::quiet_NaN();
  int predictions = 0;  // left-out markers compared
};
RepresentationChoice choose_representation(const core::MarkerTracks& tracks,
                                           const MidlineCurvatureOptions& options = {});

// κ(s,t), 1/m, with core::kCurvatureSign. NaN where a frame lacks markers or a position lies
// outside the span of the markers present. InputError for inconsistent options (naming the field).
core::Field midline_curvature(const core::MarkerTracks& tracks,
                              const MidlineCurvatureOptions& options = {});

// Not-a-knot cubic spline interpolating (x_i, y_i), x strictly increasing, n ≥ 2 (n = 2: the line,
// n = 3: the parabola). Exposed for tests.
class NotAKnotSpline {
 public:
  NotAKnotSpline(std::vector<double> x, std::vector<double> y);
  // Value and first two derivatives at x (extrapolates the end pieces outside the knots).
  void evaluate(double x, double* value, double* d1, double* d2) const;
  double front() const { return x_.front(); }
  double back() const { return x_.back(); }
  std::size_t interval(double x) const;  // the piece holding x

 private:
  std::vector<double> x_, y_, m_;  // m_: second derivatives at the knots
};

}  // namespace scincus::neuromech
