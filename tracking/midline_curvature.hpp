#pragma once
// Curvature κ(s,t) of the midline through tracked markers, built for timing the maximal convexity
// (the reference event of every phase lag).
//
// Two representations (CurvatureOptions::representation), one per kind of midline, and "auto"
// choosing between them per record (choose_representation):
//   graph — for a wave in the forward position (a sine in x: core::BodyWave, a sandfish). Per
//           frame, the markers are rotated into a heading frame (+X toward the snout, +Y to the
//           animal's left) and the lateral offset Y is interpolated against the forward position
//           X by a not-a-knot cubic spline. Body positions are anchored at the markers' known
//           body positions: a position s between markers i and i+1 lies at the fraction
//           (s − s_i)/(s_{i+1} − s_i) of the spline's arc between them. κ = Y''/(1 + Y'²)^{3/2}.
//   angle — for a wave in arc length (a serpenoid: a snake, a uniform arc-length wave), whose
//           graph in X is far from a sine once A/λ ≳ 0.15: the integral of the headward tangent
//           angle Φ(s) = ∫θ ds through the chord angles, κ = −Φ''(s).
// Each form's error on the other family: docs/neuromech.md.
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
#include "tracking/curvature_options.hpp"

namespace scincus::tracking {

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
                                           const CurvatureOptions& options = {});

// κ(s,t), 1/m, with core::kCurvatureSign. NaN where a frame lacks markers or a position lies
// outside the span of the markers present. InputError for inconsistent options (naming the field).
core::Field midline_curvature(const core::MarkerTracks& tracks,
                              const CurvatureOptions& options = {});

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

}  // namespace scincus::tracking
