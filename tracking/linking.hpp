#pragma once
// Linking detections into tracks that keep each marker's identity.
//
// Per frame: every track predicts its position (constant velocity from its last two positions, no
// extrapolation once it has been lost longer than max_gap_frames); one optimal assignment
// (Hungarian, minimum total squared distance) matches tracks to detections, each pair gated by
// gate_px plus gate_growth_px per missing frame; a track left without a detection is missing in
// that frame and coasts on its prediction (gap closing). Detections no track claims are discarded:
// the number of tracks is fixed at the start, so a false detection never starts a track.
// Identity through near-contacts comes from the joint assignment: two markers a diameter apart
// each keep the detection nearest their own prediction.
#include <vector>

#include <Eigen/Core>

#include "tracking/marker_detection.hpp"

namespace scincus::tracking {

struct LinkingOptions {
  double gate_px = 0.0;         // 0: one marker diameter
  double gate_growth_px = 0.5;  // gate growth per missing frame
  int max_gap_frames = 10;      // longer gaps count as identity breaks when re-acquired

  template <class V>
  void visit(V& v) {
    v("gate_px", gate_px, "gating radius around a prediction, px (0 = one diameter)");
    v("gate_growth_px", gate_growth_px, "gate growth per missing frame, px");
    v("max_gap_frames", max_gap_frames, "gap closed without counting an identity break, frames");
  }
};

void validate(const LinkingOptions& options);

// Minimum-cost assignment of rows to columns (rows ≤ cols not required): returns, for each row,
// its column or −1. Entries ≥ forbidden are never assigned.
std::vector<int> solve_assignment(const Eigen::MatrixXd& cost, double forbidden);

class Linker {
 public:
  // Starts one track per initial position (frame `first_frame`).
  Linker(const std::vector<Eigen::Vector2d>& initial, int first_frame, double gate_px,
         const LinkingOptions& options);

  int tracks() const { return int(tracks_.size()); }
  Eigen::Vector2d predict(int track, int frame) const;
  int last_frame(int track) const { return tracks_[std::size_t(track)].last_frame; }
  // Assigns detections of `frame` (frames must increase); returns the detection index per track
  // (−1 where missing) and updates the tracks.
  std::vector<int> link(int frame, const std::vector<Detection>& detections);
  int identity_breaks() const { return identity_breaks_; }
  int gaps_closed() const { return gaps_closed_; }

 private:
  struct Track {
    Eigen::Vector2d last = Eigen::Vector2d::Zero();
    Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // px / frame
    int last_frame = 0;
    bool has_velocity = false;
  };
  std::vector<Track> tracks_;
  double gate_px_;
  LinkingOptions options_;
  int identity_breaks_ = 0;
  int gaps_closed_ = 0;
};

}  // namespace scincus::tracking
