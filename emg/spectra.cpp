#include "emg/spectra.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>
#include <memory>
#include <mutex>

#include <fftw3.h>

#include "core/thread_scratch.hpp"
#include "core/units.hpp"

namespace scincus::emg {
namespace {

// FFTW's planner is not thread-safe; plans are made under one lock (execution is safe).
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

struct R2c {
  int n;
  double* in;
  fftw_complex* out;
  fftw_plan plan;
  explicit R2c(int size) : n(size) {
    std::lock_guard lock(planner_mutex());
    in = fftw_alloc_real(std::size_t(n));
    out = fftw_alloc_complex(std::size_t(n / 2 + 1));
    plan = fftw_plan_dft_r2c_1d(n, in, out, FFTW_ESTIMATE);
  }
  ~R2c() {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
  }
  R2c(const R2c&) = delete;
  R2c& operator=(const R2c&) = delete;
};

// One plan per transform size and thread, made once (planning costs more than a small transform;
// core/thread_scratch.hpp).
struct PlanCache {
  std::map<int, std::unique_ptr<R2c>> plans;
};

R2c& r2c_plan(int n) {
  auto& plans = core::thread_scratch<PlanCache>().plans;
  auto& plan = plans[n];
  if (!plan) plan = std::make_unique<R2c>(n);
  return *plan;
}

}  // namespace

Psd welch_psd(std::span<const double> x, double fs_hz, int segment_samples, int max_segments) {
  Psd psd;
  if (x.size() < 2 || fs_hz <= 0 || segment_samples < 2) return psd;
  const int n = std::min<int>(segment_samples, int(x.size()));
  const int step = std::max(1, n / 2);
  std::vector<double> window(static_cast<std::size_t>(n));
  double window_power = 0.0;
  for (int i = 0; i < n; ++i) {
    // Periodic Hann, as scipy's default.
    window[std::size_t(i)] = 0.5 - 0.5 * std::cos(2.0 * core::kPi * i / n);
    window_power += window[std::size_t(i)] * window[std::size_t(i)];
  }
  R2c& fft = r2c_plan(n);
  const int bins = n / 2 + 1;
  psd.power.assign(std::size_t(bins), 0.0);
  int segments = 0;
  std::vector<std::size_t> starts;
  for (std::size_t start = 0; start + std::size_t(n) <= x.size(); start += std::size_t(step))
    starts.push_back(start);
  if (max_segments > 0 && starts.size() > std::size_t(max_segments)) {
    const std::size_t last = x.size() - std::size_t(n), count = std::size_t(max_segments);
    starts.resize(count);
    for (std::size_t i = 0; i < count; ++i)
      starts[i] = count > 1 ? std::size_t(double(last) * double(i) / double(count - 1)) : 0;
  }
  for (const std::size_t start : starts) {
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += x[start + std::size_t(i)];
    mean /= n;
    for (int i = 0; i < n; ++i) {
      fft.in[i] = (x[start + std::size_t(i)] - mean) * window[std::size_t(i)];
    }
    fftw_execute(fft.plan);
    for (int k = 0; k < bins; ++k) {
      psd.power[std::size_t(k)] += fft.out[k][0] * fft.out[k][0] + fft.out[k][1] * fft.out[k][1];
    }
    ++segments;
  }
  const double scale = 1.0 / (fs_hz * window_power * segments);
  psd.frequency_hz.resize(std::size_t(bins));
  for (int k = 0; k < bins; ++k) {
    double p = psd.power[std::size_t(k)] * scale;
    // One-sided: double every bin except DC and (for even n) Nyquist.
    if (k != 0 && !(n % 2 == 0 && k == n / 2)) p *= 2.0;
    psd.power[std::size_t(k)] = p;
    psd.frequency_hz[std::size_t(k)] = fs_hz * k / n;
  }
  return psd;
}

double mean_frequency(const Psd& psd) {
  double total = 0.0, moment = 0.0;
  for (std::size_t k = 0; k < psd.power.size(); ++k) {
    total += psd.power[k];
    moment += psd.power[k] * psd.frequency_hz[k];
  }
  return total > 0 ? moment / total : std::numeric_limits<double>::quiet_NaN();
}

double median_frequency(const Psd& psd) {
  double total = 0.0;
  for (double p : psd.power) total += p;
  if (!(total > 0)) return std::numeric_limits<double>::quiet_NaN();
  double cumulative = 0.0;
  for (std::size_t k = 0; k < psd.power.size(); ++k) {
    const double next = cumulative + psd.power[k];
    if (next >= total / 2.0) {
      if (k == 0) return psd.frequency_hz[0];
      const double fraction = (total / 2.0 - cumulative) / psd.power[k];
      const double df = psd.frequency_hz[k] - psd.frequency_hz[k - 1];
      return psd.frequency_hz[k - 1] + df * fraction;
    }
    cumulative = next;
  }
  return psd.frequency_hz.back();
}

std::vector<double> hilbert_envelope(std::span<const double> x) {
  const int n = int(x.size());
  std::vector<double> result(x.size(), 0.0);
  if (n == 0) return result;
  fftw_complex* buffer;
  fftw_plan forward, backward;
  {
    std::lock_guard lock(planner_mutex());
    buffer = fftw_alloc_complex(std::size_t(n));
    forward = fftw_plan_dft_1d(n, buffer, buffer, FFTW_FORWARD, FFTW_ESTIMATE);
    backward = fftw_plan_dft_1d(n, buffer, buffer, FFTW_BACKWARD, FFTW_ESTIMATE);
  }
  for (int i = 0; i < n; ++i) {
    buffer[i][0] = x[std::size_t(i)];
    buffer[i][1] = 0.0;
  }
  fftw_execute(forward);
  for (int k = 1; k < n; ++k) {
    const bool positive = k < (n + 1) / 2;
    const bool nyquist = n % 2 == 0 && k == n / 2;
    const double factor = positive ? 2.0 : (nyquist ? 1.0 : 0.0);
    buffer[k][0] *= factor;
    buffer[k][1] *= factor;
  }
  fftw_execute(backward);
  for (int i = 0; i < n; ++i) {
    result[std::size_t(i)] = std::hypot(buffer[i][0], buffer[i][1]) / n;
  }
  {
    std::lock_guard lock(planner_mutex());
    fftw_destroy_plan(forward);
    fftw_destroy_plan(backward);
    fftw_free(buffer);
  }
  return result;
}

double mean_square(std::span<const double> x) {
  double sum = 0.0;
  for (double v : x) sum += v * v;
  return sum / double(std::max<std::size_t>(1, x.size()));
}

std::vector<double> autocovariance(std::span<const double> x, std::size_t max_lag) {
  const std::size_t m = x.size();
  if (m == 0) return {};
  max_lag = std::min(max_lag, m - 1);
  std::size_t n = 1;
  while (n < 2 * m) n *= 2;
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= double(m);
  // Both transforms use the cached real-to-complex plan: |X|² is real and even, so its inverse
  // transform is its forward one over n.
  R2c& fft = r2c_plan(int(n));
  for (std::size_t i = 0; i < n; ++i) fft.in[i] = i < m ? x[i] - mean : 0.0;
  fftw_execute(fft.plan);
  for (std::size_t k = 0; k <= n / 2; ++k)
    fft.in[k] = fft.out[k][0] * fft.out[k][0] + fft.out[k][1] * fft.out[k][1];
  for (std::size_t k = n / 2 + 1; k < n; ++k) fft.in[k] = fft.in[n - k];
  fftw_execute(fft.plan);
  std::vector<double> r(max_lag + 1);
  for (std::size_t k = 0; k <= max_lag; ++k) r[k] = fft.out[k][0] / double(n) / double(m);
  return r;
}

}  // namespace scincus::emg
