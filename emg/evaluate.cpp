#include "emg/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scincus::emg {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(mid)));
  }
  return m;
}

double overlap(const core::Burst& a, const core::Burst& b) {
  return std::max(0.0, std::min(a.offset_s, b.offset_s) - std::max(a.onset_s, b.onset_s));
}

}  // namespace

double DetectionScore::median_onset_error_s() const {
  return median(onset_errors_s);
}
double DetectionScore::median_offset_error_s() const {
  return median(offset_errors_s);
}

DetectionScore score_detection(const core::BurstTable& truth, const core::BurstTable& detected,
                               int channels, double duration_s) {
  DetectionScore score;
  score.truth_count = int(truth.size());
  score.detected_count = int(detected.size());
  std::vector<bool> used(detected.size(), false);
  double active_s = 0.0;
  for (const auto& t : truth) {
    active_s += t.offset_s - t.onset_s;
    int best = -1;
    double best_overlap = 0.0;
    for (std::size_t j = 0; j < detected.size(); ++j) {
      if (used[j] || detected[j].channel != t.channel) continue;
      const double o = overlap(t, detected[j]);
      if (o > best_overlap) {
        best_overlap = o;
        best = int(j);
      }
    }
    if (best < 0) {
      ++score.missed;
      continue;
    }
    used[std::size_t(best)] = true;
    ++score.matched;
    const auto& d = detected[std::size_t(best)];
    if (!t.open_onset) score.onset_errors_s.push_back(std::abs(d.onset_s - t.onset_s));
    if (!t.open) score.offset_errors_s.push_back(std::abs(d.offset_s - t.offset_s));
  }
  for (std::size_t j = 0; j < detected.size(); ++j) {
    if (used[j]) continue;
    bool overlaps_any = false;
    for (const auto& t : truth) {
      if (t.channel == detected[j].channel && overlap(t, detected[j]) > 0) overlaps_any = true;
    }
    if (!overlaps_any) ++score.false_bursts;
  }
  score.rest_minutes = (channels * duration_s - active_s) / 60.0;
  return score;
}

}  // namespace scincus::emg
