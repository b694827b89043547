#pragma once
// Ordering markers snout to tail along the body chain.
//
// Markers sit along the midline, so the chain is the shortest path through them: the longest path
// of their minimum spanning tree, with any marker off that path inserted where it lengthens the
// chain least. Which end is the snout follows from the motion: the animal moves head first, so the
// snout end is the one ahead along the mean displacement over the trial.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "tracking/pixel_tracks.hpp"

namespace scincus::tracking {

// Indices of the points in chain order, from one end to the other.
std::vector<int> chain_order(const std::vector<Eigen::Vector2d>& points);

// +1 when column 0 of the tracks is the snout end (it leads the mean motion), −1 when the last
// column is, nullopt when the mean motion is too small (< min_travel_px) to tell.
std::optional<int> snout_side(const PixelTracks& tracks, double min_travel_px = 2.0);

// Reorders the columns of tracks (already in chain order) so marker 0 is the snout; returns false
// (order unchanged) when the motion cannot tell the snout end.
bool order_snout_to_tail(PixelTracks& tracks, double min_travel_px = 2.0);

}  // namespace scincus::tracking
