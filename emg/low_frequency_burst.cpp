#include "emg/low_frequency_burst.hpp"

#include <algorithm>
#include <cmath>

#include "emg/highband_power.hpp"
#include "emg/spectra.hpp"

namespace scincus::emg {

namespace {

// Σ_{|k|<L} (1 − |k|/L) c(k)² for a one-sided sequence c(0), c(1), …: the sum in the variance of
// the mean of x² over L samples of a Gaussian x with autocovariance c (var = 2/L · this).
double bartlett_sum(const std::vector<double>& c, double length) {
  double sum = 0.0;
  for (std::size_t k = 0; k < c.size() && double(k) < length; ++k)
    sum += (k == 0 ? 1.0 : 2.0) * (1.0 - double(k) / length) * c[k] * c[k];
  return sum;
}

// The chi-square quantile with ν degrees of freedom at the normal quantile z, over ν (Wilson &
// Hilferty 1931): (1 − 2/(9ν) + z √(2/(9ν)))³.
double chi_square_quantile_over_nu(double nu, double z) {
  const double c = 2.0 / (9.0 * nu);
  return std::pow(std::max(0.0, 1.0 - c + z * std::sqrt(c)), 3.0);
}

}  // namespace

LowFrequencyBurstTest::LowFrequencyBurstTest(std::span<const double> filtered,
                                             std::size_t rest_start, std::size_t rest_end,
                                             double level, double fs_hz,
                                             const BurstOptions& options)
    : h_(options.h), level_(level) {
  rest_end = std::min(rest_end, filtered.size());
  if (rest_end < rest_start + 2) return;  // no rest to measure: accepts() refuses everything
  const std::span<const double> rest = filtered.subspan(rest_start, rest_end - rest_start);
  rho_ = autocovariance(rest, std::min(rest.size() - 1, samples_of(100.0, fs_hz)));
  if (rho_.empty() || !(rho_[0] > 0.0)) return;  // a flat rest: accepts() refuses everything
  const double r0 = rho_[0];
  for (double& v : rho_) v /= r0;
  highpass_ =
      butterworth(FilterKind::highpass, 8, options.spike_reject_hz, 0, fs_hz, "spike_reject_hz");
  lead_ = std::size_t(settling_samples(highpass_));
  std::vector<double> high;
  rest_high_ = highband_power(filtered, rest_start, rest_end, highpass_, lead_, &high);
  high_cov_ = autocovariance(high, std::min(high.size() - 1, samples_of(20.0, fs_hz)));
}

double LowFrequencyBurstTest::in_band_threshold(double length) const {
  if (rho_.empty() || !(rho_[0] > 0.0)) return 0.0;
  const double nu = length / bartlett_sum(rho_, length);
  return level_ * chi_square_quantile_over_nu(nu, h_);
}

bool LowFrequencyBurstTest::accepts(std::span<const double> filtered,
                                    const Interval& candidate) const {
  const std::size_t end = std::min(candidate.offset, filtered.size());
  if (candidate.onset >= end || high_cov_.empty() || !(level_ > 0.0) || !(rest_high_ > 0.0)) {
    return false;
  }
  const double length = double(end - candidate.onset);
  // 1. In-band against the chi-square of the rest's effective degrees of freedom.
  const double in_band = mean_square(filtered.subspan(candidate.onset, end - candidate.onset));
  if (!(in_band >= in_band_threshold(length))) return false;
  // 2. A rise above spike_reject_hz.
  const double high = highband_power(filtered, candidate.onset, end, highpass_, lead_);
  const double high_sd = std::sqrt(2.0 * bartlett_sum(high_cov_, length) / length);
  if (!(high >= rest_high_ + high_band_z * high_sd)) return false;
  // 3. The shape: the relative rise above spike_reject_hz against the relative rise in-band.
  return high / rest_high_ - 1.0 >= shape_ratio * (in_band / level_ - 1.0);
}

}  // namespace scincus::emg
