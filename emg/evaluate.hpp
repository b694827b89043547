#pragma once
// Scoring detected bursts against a ground truth (synthetic records): onset/offset errors of
// matched pairs, missed bursts, and false bursts per minute of rest.
#include <vector>

#include "core/burst.hpp"

namespace scincus::emg {

struct DetectionScore {
  int truth_count = 0;
  int detected_count = 0;
  int matched = 0;
  int missed = 0;                       // truth bursts overlapped by no detection
  int false_bursts = 0;                 // detections overlapping no truth burst
  double rest_minutes = 0.0;            // total time outside truth bursts, all channels
  std::vector<double> onset_errors_s;   // |detected − truth| per matched pair (closed onsets)
  std::vector<double> offset_errors_s;  // closed offsets only
  double median_onset_error_s() const;
  double median_offset_error_s() const;
  double false_per_minute() const { return rest_minutes > 0 ? false_bursts / rest_minutes : 0.0; }
  double missed_fraction() const { return truth_count ? double(missed) / truth_count : 0.0; }
};

// Each truth burst is matched to the detection on the same channel that overlaps it most (a
// detection is used once). duration_s: record length per channel (for the rest time).
DetectionScore score_detection(const core::BurstTable& truth, const core::BurstTable& detected,
                               int channels, double duration_s);

}  // namespace scincus::emg
