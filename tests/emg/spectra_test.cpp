// Spectra (FFTW) against analytic references.
#include <gtest/gtest.h>

#include <cmath>

#include "core/units.hpp"
#include "emg/spectra.hpp"

namespace scincus::emg {
namespace {

using core::kPi;

// Reference: Parseval. The one-sided density integrates to the variance; a sinusoid of amplitude A
// puts A²/2 into the bins around its frequency, and the median frequency is that frequency.
TEST(Welch, SinusoidPowerAndMedianFrequency) {
  const double fs = 1000.0, f = 125.0;  // exactly on a bin for 256-sample segments
  std::vector<double> x(4096);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 2.0 * std::sin(2 * kPi * f * double(i) / fs);
  const Psd psd = welch_psd(x, fs, 256);
  double total = 0.0;
  for (double p : psd.power) total += p * fs / 256;
  EXPECT_NEAR(total, 2.0, 0.02);  // A²/2 with A = 2 (Hann leakage stays in neighbouring bins)
  EXPECT_NEAR(median_frequency(psd), f, fs / 256);
  EXPECT_NEAR(mean_frequency(psd), f, 0.5);
}

// Reference: the analytic signal of A·cos(ωn) over an integer number of periods is A·e^{iωn}, so
// its magnitude is exactly A.
TEST(Hilbert, EnvelopeOfCosineIsItsAmplitude) {
  std::vector<double> x(1000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 3.0 * std::cos(2 * kPi * 50.0 * double(i) / 1000.0);
  const auto e = hilbert_envelope(x);
  for (double v : e) EXPECT_NEAR(v, 3.0, 1e-9);
}

}  // namespace
}  // namespace scincus::emg
