#pragma once
// Spectra with FFTW: Welch power spectral density, mean and median frequency, and the analytic
// signal's magnitude (Hilbert envelope).
#include <cstddef>
#include <span>
#include <vector>

namespace scincus::emg {

struct Psd {
  std::vector<double> frequency_hz;
  std::vector<double> power;  // one-sided density, units²/Hz
};

// Welch's method: Hann windows of segment_samples (a power of two is fastest) with 50 % overlap,
// linear detrend-free (mean removed per segment), density scaling like scipy.signal.welch. A signal
// shorter than one segment uses one segment of its own length. max_segments > 0 averages at most
// that many segments, spread evenly over the record (a cheap spectrum of a long record).
Psd welch_psd(std::span<const double> x, double fs_hz, int segment_samples = 1024,
              int max_segments = 0);

// Power-weighted mean frequency and the frequency splitting the power in two halves
// (interpolated between bins). NaN when the spectrum has no power.
double mean_frequency(const Psd& psd);
double median_frequency(const Psd& psd);

// |analytic signal| by FFT (zero the negative frequencies, double the positive ones).
std::vector<double> hilbert_envelope(std::span<const double> x);

// The biased autocovariance R(k) = (1/m) Σ_i (x_i − x̄)(x_{i+k} − x̄) for k = 0 … max_lag (capped at
// m − 1), by FFT (Wiener–Khinchin, zero-padded to at least 2m so that lags do not wrap).
std::vector<double> autocovariance(std::span<const double> x, std::size_t max_lag);

// (1/m) Σ x_i², the power of a stretch (0 for an empty one).
double mean_square(std::span<const double> x);

}  // namespace scincus::emg
