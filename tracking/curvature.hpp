#pragma once
// Curvature κ(s,t) of the midline through the ordered markers (marker 0 the most snout-ward).
//
// Two estimates, as labs report them:
//   spline  — per frame, a smoothing cubic spline x(s), y(s) through the markers parametrized by
//             cumulative chord length from the snout (≈ arc length), κ = (x' y'' − y' x'') /
//             (x'² + y'²)^{3/2} evaluated at the requested body positions;
//   segment — the turning angle between consecutive marker segments at each interior marker,
//             (signed, radians; and that angle divided by the mean of the two segment lengths as a
//             curvature estimate).
// Sign (docs/DESIGN.md §3, core::kCurvatureSign): κ > 0 where the body is concave on the left.
// Walking from the tail toward the snout, a left turn is positive, matching
// core::BodyWave::curvature.
#include <string>
#include <vector>

#include "core/field.hpp"
#include "core/hdf5_file.hpp"
#include "core/marker_tracks.hpp"
#include "tracking/curvature_options.hpp"
#include "tracking/midline_curvature.hpp"

namespace scincus::tracking {

// κ(s,t), 1/m, with core::kCurvatureSign, by options.representation: the natural spline
// (spline_curvature) or the midline estimators (midline_curvature; with "auto" the choice made
// and its prediction errors are returned in *choice when given). InputError for bad options.
core::Field body_curvature(const core::MarkerTracks& tracks, const CurvatureOptions& options = {},
                           RepresentationChoice* choice = nullptr);

// κ(s,t) from the (smoothing) natural spline whatever options.representation says, 1/m, with
// core::kCurvatureSign. NaN where a frame lacks markers or a position lies outside the markers'
// span.
core::Field spline_curvature(const core::MarkerTracks& tracks,
                             const CurvatureOptions& options = {});

// Turning angle at each interior marker (rad, times × (markers − 2)); positions are the markers'
// mean arc length from the snout. Same sign convention.
core::Field segment_angles(const core::MarkerTracks& tracks);

// Writes /kinematics/curvature (spline; with /kinematics/positions_s and times_s) and
// /kinematics/segment_angle/segment_angle via core::write_field.
void write_curvature(core::Hdf5File& file, const core::Field& curvature,
                     const core::Field& segment_angle);

}  // namespace scincus::tracking
