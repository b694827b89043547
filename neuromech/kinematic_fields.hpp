#pragma once
// Space-time fields of the kinematics for figures: the lateral displacement of each marker from
// the body's mean line, in the frame travelling with the animal.
#include "core/field.hpp"
#include "core/marker_tracks.hpp"

namespace scincus::neuromech {

// Lateral displacement Y(s,t) (m, + to the animal's left) of each marker: positions rotated so that
// +X is the heading (radians to lab +x, e.g. the wave fit's), minus the frame's mean Y. Positions
// are the markers' mean chord distance from marker 0 plus first_marker_s_m. NaN where missing.
core::Field lateral_displacement_field(const core::MarkerTracks& tracks, double heading_rad,
                                       double first_marker_s_m = 0.0);

}  // namespace scincus::neuromech
