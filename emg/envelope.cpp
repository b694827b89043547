#include "emg/envelope.hpp"

#include <algorithm>
#include <cmath>

#include "emg/filters.hpp"

namespace scincus::emg {

void lowpass_in_place(std::vector<double>& x, double fs_hz, double cutoff_hz, int order) {
  const Sos sos =
      butterworth(FilterKind::lowpass, order, 0.0, cutoff_hz, fs_hz, "envelope low-pass");
  // A rectified signal is noise-like at its ends: mirror padding, long enough to settle.
  sosfiltfilt(sos, x, settling_samples(sos), Padding::even);
}

std::vector<double> rectify_lowpass(std::span<const double> x, double fs_hz, double cutoff_hz,
                                    int order) {
  std::vector<double> e(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) e[i] = std::abs(x[i]);
  lowpass_in_place(e, fs_hz, cutoff_hz, order);
  return e;
}

std::vector<double> moving_rms(std::span<const double> x, int window_samples) {
  const std::size_t n = x.size();
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i] * x[i];
  const std::ptrdiff_t half_left = std::max(0, window_samples - 1) / 2;
  const std::ptrdiff_t half_right = std::max(0, window_samples) / 2;
  std::vector<double> result(n);
  for (std::ptrdiff_t i = 0; i < std::ptrdiff_t(n); ++i) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, i - half_left);
    const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(std::ptrdiff_t(n), i + half_right + 1);
    const double mean_square =
        (prefix[std::size_t(hi)] - prefix[std::size_t(lo)]) / double(hi - lo);
    result[std::size_t(i)] = std::sqrt(std::max(0.0, mean_square));
  }
  return result;
}

std::vector<double> tkeo(std::span<const double> x) {
  const std::size_t n = x.size();
  std::vector<double> psi(n, 0.0);
  if (n < 3) {
    for (std::size_t i = 0; i < n; ++i) psi[i] = x[i] * x[i];
    return psi;
  }
  for (std::size_t i = 1; i + 1 < n; ++i) psi[i] = x[i] * x[i] - x[i - 1] * x[i + 1];
  psi[0] = psi[1];
  psi[n - 1] = psi[n - 2];
  return psi;
}

}  // namespace scincus::emg
