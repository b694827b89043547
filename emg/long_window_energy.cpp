#include "emg/long_window_energy.hpp"

#include <algorithm>
#include <cmath>

#include "emg/spectra.hpp"

namespace scincus::emg {

namespace {

// The centred moving mean square on a grid of blocks of `step` samples: the value at block j
// averages the `blocks` blocks centred on it (clipped at the record's ends). The statistic moves
// little within a sixteenth of its window, and the edges of what it finds are refined later, so
// a sample-by-sample statistic would cost 16× the work for nothing; each value is summed afresh
// from its blocks (no running difference carrying the rounding error of an artefact).
std::vector<double> block_mean_square(std::span<const double> x, std::size_t step,
                                      std::size_t blocks) {
  const std::size_t n = x.size(), count = (n + step - 1) / step;
  std::vector<double> sum(count, 0.0);
  for (std::size_t j = 0; j < count; ++j) {  // block by block: no division per sample
    double s = 0.0;
    for (std::size_t i = j * step, end = std::min(n, i + step); i < end; ++i) s += x[i] * x[i];
    sum[j] = s;
  }
  std::vector<double> out(count);
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t lo = j > blocks / 2 ? j - blocks / 2 : 0, hi = std::min(count, lo + blocks);
    double s = 0.0;
    for (std::size_t q = lo; q < hi; ++q) s += sum[q];
    out[j] = s / double(std::min(n, hi * step) - lo * step);
  }
  return out;
}

// Mean square of the rest window and the SD of its W-sample mean square, Gaussian model:
// var = (2/W²) Σ_{|k|<W} (W − |k|) R(k)², R the biased autocovariance estimate (it tapers the
// long lags the short rest window measures poorly).
void rest_statistics(std::span<const double> rest, std::size_t window, double& mean_sq,
                     double& sd) {
  mean_sq = mean_square(rest);
  const std::vector<double> r = autocovariance(rest, window - 1);
  double var = 0.0;
  for (std::size_t k = 0; k < r.size(); ++k)
    var += (k == 0 ? 1.0 : 2.0) * double(window - k) * r[k] * r[k];
  sd = std::sqrt(std::max(0.0, 2.0 * var)) / double(window);
}

double median_of(std::vector<double>& v) {
  const auto middle = v.begin() + std::ptrdiff_t(v.size() / 2);
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

}  // namespace

LongWindowEnergy::LongWindowEnergy(std::span<const double> filtered, std::size_t rest_start,
                                   std::size_t rest_end, std::size_t window, double h,
                                   std::span<const Interval> found, std::size_t margin)
    : step_(std::max<std::size_t>(1, window / 16)), size_(filtered.size()) {
  const std::size_t blocks = std::max<std::size_t>(1, window / step_);
  window = blocks * step_;
  window_ = window;
  h_ = h;
  ms_ = block_mean_square(filtered, step_, blocks);
  rest_end = std::min(rest_end, size_);
  double rest_sq = 0.0, rest_sd = 0.0;
  rest_statistics(filtered.subspan(rest_start, rest_end > rest_start ? rest_end - rest_start : 0),
                  window, rest_sq, rest_sd);
  level_ = rest_sq;
  spread_ = rest_sd;
  // The statistic where its window is `margin` clear of every burst found so far.
  std::vector<double> background;
  background.reserve(ms_.size());
  const std::size_t clear = margin + window / 2 + step_;
  std::size_t next = 0;  // first found burst not yet behind the block
  for (std::size_t j = 0; j < ms_.size(); ++j) {
    const std::size_t centre = j * step_ + step_ / 2;
    while (next < found.size() && found[next].offset + clear <= centre) ++next;
    if (next < found.size() && found[next].onset < centre + clear) continue;
    background.push_back(ms_[j]);
  }
  // Ten windows' worth at least: fewer are too few independent values for a median and a MAD.
  if (background.size() * step_ >= 10 * window && rest_sq > 0.0) {
    const double level = median_of(background);
    for (double& v : background) v = std::abs(v - level);
    const double mad_sd = 1.4826 * median_of(background);
    level_ = level;
    spread_ = std::max(mad_sd, rest_sd * level / rest_sq);
    from_background_ = true;
  }
  threshold_ = level_ + h * spread_;
}

bool LongWindowEnergy::significant(std::span<const double> filtered, const Interval& iv) const {
  const std::size_t end = std::min(iv.offset, filtered.size());
  if (iv.onset >= end || !(spread_ > 0.0)) return false;
  const std::size_t length = end - iv.onset;
  const double sd = spread_ * std::sqrt(double(window_) / double(length));
  return mean_square(filtered.subspan(iv.onset, length)) >= level_ + h_ * sd;
}

std::vector<Interval> LongWindowEnergy::candidates() const {
  std::vector<Interval> out;
  if (!(spread_ > 0.0)) return out;
  const std::size_t n = ms_.size();
  std::size_t i = 0;
  while (i < n) {
    if (!(ms_[i] > threshold_)) {
      ++i;
      continue;
    }
    std::size_t peak = i;
    for (; i < n && ms_[i] > threshold_; ++i)
      if (ms_[i] > ms_[peak]) peak = i;
    const double half = level_ + 0.5 * (ms_[peak] - level_);
    std::size_t onset = peak, offset = peak + 1;
    while (onset > 0 && ms_[onset - 1] > half) --onset;
    while (offset < n && ms_[offset] > half) ++offset;
    out.push_back({onset * step_, std::min(size_, offset * step_)});
    i = std::max(i, offset);
  }
  return out;
}

}  // namespace scincus::emg
