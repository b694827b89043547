#include "emg/hysteresis_extent.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scincus::emg {

HysteresisExtent::HysteresisExtent(std::span<const double> filtered, std::size_t rest_start,
                                   std::size_t rest_end, std::size_t window, double h)
    : x_(filtered), window_(std::max<std::size_t>(1, window)), half_(window_ / 2) {
  // Rest statistics of the RMS itself, as the detector's are of its envelope.
  rest_end = std::min(rest_end, x_.size());
  std::vector<double> rms;
  double sum = 0.0;
  for (std::size_t i = rest_start; i < rest_end; ++i) {
    sum = i == rest_start ? sum_at(i) : sum_after(i, sum);
    rms.push_back(std::sqrt(std::max(0.0, sum) / double(window_)));
  }
  double mean = 0.0, ss = 0.0;
  for (double v : rms) mean += v;
  mean /= double(std::max<std::size_t>(1, rms.size()));
  for (double v : rms) ss += (v - mean) * (v - mean);
  const double sd = std::sqrt(ss / double(std::max<std::size_t>(2, rms.size()) - 1));
  const double low = mean + std::max(0.0, h - hysteresis_margin_sd) * sd;
  low_sq_ = low * low * double(window_);
  const double edge = mean + edge_sd * sd;
  edge_sq_ = edge * edge * double(window_);
}

double HysteresisExtent::sum_at(std::size_t centre) const {
  const std::size_t lo = centre > half_ ? centre - half_ : 0;
  const std::size_t hi = std::min(x_.size(), lo + window_);
  double sum = 0.0;
  for (std::size_t i = lo; i < hi; ++i) sum += x_[i] * x_[i];
  // Windows clipped at the record's ends are scaled to the full length.
  return hi > lo ? sum * double(window_) / double(hi - lo) : 0.0;
}

double HysteresisExtent::sum_after(std::size_t centre, double previous) const {
  const std::size_t lo = centre > half_ ? centre - half_ : 0;
  if (centre <= half_ || lo + window_ > x_.size()) return sum_at(centre);
  // Both windows whole: one sample in, one out.
  return previous + x_[lo + window_ - 1] * x_[lo + window_ - 1] - x_[lo - 1] * x_[lo - 1];
}

double HysteresisExtent::sum_before(std::size_t centre, double next) const {
  const std::size_t lo = centre > half_ ? centre - half_ : 0;
  if (centre < half_ || lo + window_ >= x_.size()) return sum_at(centre);
  return next + x_[lo] * x_[lo] - x_[lo + window_] * x_[lo + window_];
}

std::size_t HysteresisExtent::walk_back(std::size_t from, double level_sq) const {
  std::size_t on = from;
  for (double sum = sum_at(from); on > 0; --on) {
    sum = sum_before(on - 1, sum);
    if (!(sum > level_sq)) break;
  }
  return on;
}

std::size_t HysteresisExtent::walk_on(std::size_t from, double level_sq) const {
  std::size_t off = from + 1;
  for (double sum = sum_at(from); off < x_.size(); ++off) {
    sum = sum_after(off, sum);
    if (!(sum > level_sq)) break;
  }
  return off;
}

std::optional<Interval> HysteresisExtent::extent(Interval run) const {
  const std::size_t n = x_.size();
  if (n == 0 || run.onset >= run.offset || run.offset > n) return std::nullopt;
  // Grown from the run's strongest point (a merged run may dip between its pieces).
  std::size_t middle = run.onset;
  double strongest = -1.0, sum = 0.0;
  for (std::size_t i = run.onset; i < run.offset; ++i) {
    sum = i == run.onset ? sum_at(i) : sum_after(i, sum);
    if (sum > strongest) {
      strongest = sum;
      middle = i;
    }
  }
  if (!(strongest > low_sq_)) return std::nullopt;
  Interval extent{std::min(walk_back(middle, low_sq_), run.onset),
                  std::max(walk_on(middle, low_sq_), run.offset)};
  if (extent.offset - extent.onset < window_) return std::nullopt;
  extent.onset = walk_back(extent.onset, edge_sq_);
  extent.offset = walk_on(extent.offset - 1, edge_sq_);
  return extent;
}

}  // namespace scincus::emg
