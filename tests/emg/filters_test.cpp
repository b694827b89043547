// Filter design and zero-phase application against analytic references.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/error.hpp"
#include "core/units.hpp"
#include "emg/filters.hpp"

namespace scincus::emg {
namespace {

using core::kPi;

// Reference: the closed-form bilinear transform of the 2nd-order Butterworth low-pass
// H(s) = 1/(s² + √2 s + 1) with prewarping, K = tan(π fc/fs):
// b = K²/D·[1, 2, 1], a = [1, 2(K² − 1)/D, (1 − √2 K + K²)/D], D = 1 + √2 K + K².
// (For fc/fs = 0.1 this is scipy.signal.butter(2, 0.2): b0 = 0.06745527, a1 = −1.1429805.)
TEST(Butterworth, SecondOrderLowpassMatchesClosedForm) {
  const double fs = 1000.0, fc = 100.0;
  const Sos sos = butterworth(FilterKind::lowpass, 2, 0.0, fc, fs);
  ASSERT_EQ(sos.sections.size(), 1u);
  const double k = std::tan(kPi * fc / fs);
  const double d = 1.0 + std::sqrt(2.0) * k + k * k;
  const Section& s = sos.sections[0];
  EXPECT_NEAR(s.b0, k * k / d, 1e-14);
  EXPECT_NEAR(s.b1, 2 * k * k / d, 1e-14);
  EXPECT_NEAR(s.b2, k * k / d, 1e-14);
  EXPECT_NEAR(s.a1, 2 * (k * k - 1) / d, 1e-14);
  EXPECT_NEAR(s.a2, (1 - std::sqrt(2.0) * k + k * k) / d, 1e-14);
  EXPECT_NEAR(s.b0, 0.06745527, 1e-8);
  EXPECT_NEAR(s.a1, -1.1429805, 1e-7);
}

// Reference: a Butterworth response is exactly 1/√2 at each (prewarped) edge and 1 at the
// passband reference, and its magnitude is |H|² = 1/(1 + (ω/ωc)^(2N)) in the warped variable.
TEST(Butterworth, EdgesAreMinus3dBForEveryKindAndOrder) {
  const double fs = 10000.0;
  for (int order : {1, 2, 3, 4, 6, 8}) {
    const Sos lp = butterworth(FilterKind::lowpass, order, 0, 400, fs);
    EXPECT_NEAR(lp.magnitude(400, fs), 1 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(lp.magnitude(0, fs), 1.0, 1e-12);
    const Sos hp = butterworth(FilterKind::highpass, order, 20, 0, fs);
    EXPECT_NEAR(hp.magnitude(20, fs), 1 / std::sqrt(2.0), 1e-12) << order;
    EXPECT_NEAR(hp.magnitude(fs / 2, fs), 1.0, 1e-12);
    // Warped-frequency magnitude law at another frequency.
    const double w = std::tan(kPi * 800 / fs) / std::tan(kPi * 400 / fs);
    EXPECT_NEAR(lp.magnitude(800, fs), 1 / std::sqrt(1 + std::pow(w, 2 * order)), 1e-12);
  }
  for (int order : {2, 4, 8, 12}) {
    const Sos bp = butterworth(FilterKind::bandpass, order, 20, 450, fs);
    EXPECT_EQ(bp.sections.size(), std::size_t(order / 2));
    EXPECT_NEAR(bp.magnitude(20, fs), 1 / std::sqrt(2.0), 1e-10) << order;
    EXPECT_NEAR(bp.magnitude(450, fs), 1 / std::sqrt(2.0), 1e-10) << order;
    const double centre =
        fs / kPi * std::atan(std::sqrt(std::tan(kPi * 20 / fs) * std::tan(kPi * 450 / fs)));
    EXPECT_NEAR(bp.magnitude(centre, fs), 1.0, 1e-10);
  }
}

// Reference: a filter whose poles all lie strictly inside the unit circle has a decaying impulse
// response. The same 8th-order 10–500 Hz band-pass at 10 kHz expanded into one polynomial a(z)
// loses its poles: rounding the expanded coefficients (which span 8 orders of magnitude of
// cancellation) moves the clustered poles near z = 1 by more than their distance to the circle.
TEST(Butterworth, HighOrderBandpassIsStableAsSectionsNotAsTransferFunction) {
  const double fs = 10000.0;
  const Sos sos = butterworth(FilterKind::bandpass, 8, 10, 500, fs);
  double max_pole = 0.0;
  for (auto p : sos.poles()) max_pole = std::max(max_pole, std::abs(p));
  EXPECT_LT(max_pole, 1.0);
  EXPECT_GT(max_pole, 0.99);  // the 10 Hz poles sit close to z = 1
  std::vector<double> impulse(40000, 0.0);
  impulse[0] = 1.0;
  auto sos_response = impulse;
  sosfilt(sos, sos_response);
  double tail = 0.0;
  for (std::size_t i = 30000; i < sos_response.size(); ++i) tail += std::abs(sos_response[i]);
  EXPECT_LT(tail, 1e-10);

  // The transfer-function form, in the single precision many DSP chains use for coefficients:
  std::vector<double> b, a;
  sos_to_tf(sos, b, a);
  std::vector<double> a_rounded(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) a_rounded[i] = double(float(a[i]));
  double max_root = 0.0;
  for (auto p : polynomial_roots(a_rounded)) max_root = std::max(max_root, std::abs(p));
  EXPECT_GT(max_root, 1.0) << "rounded transfer function should have a pole outside |z| = 1";
  auto tf_response = impulse;
  std::vector<double> b_rounded(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) b_rounded[i] = double(float(b[i]));
  tf_filter(b_rounded, a_rounded, tf_response);
  const double last = tf_response.back();
  EXPECT_FALSE(std::isfinite(last) && std::abs(last) < 1.0)
      << "the transfer-function form diverges";

  // scipy and MATLAB call butter(8, [10, 500], 'bandpass') "8th order" too, but it has 16 poles
  // (an 8th-order prototype). That one fails as a transfer function even in double precision
  // (12 poles already do; the 8-pole one in double is still stable, its response 5e-6 off),
  // while its sections stay stable with a decaying impulse response.
  for (const int poles : {12, 16}) {
    const Sos high = butterworth(FilterKind::bandpass, poles, 10, 500, fs);
    double sos_pole = 0.0;
    for (auto p : high.poles()) sos_pole = std::max(sos_pole, std::abs(p));
    EXPECT_LT(sos_pole, 1.0) << poles;
    auto y = impulse;
    sosfilt(high, y);
    double high_tail = 0.0;
    for (std::size_t i = 30000; i < y.size(); ++i) high_tail += std::abs(y[i]);
    EXPECT_LT(high_tail, 1e-6) << poles;
    std::vector<double> hb, ha;
    sos_to_tf(high, hb, ha);
    double tf_pole = 0.0;
    for (auto p : polynomial_roots(ha)) tf_pole = std::max(tf_pole, std::abs(p));
    EXPECT_GT(tf_pole, 1.0) << poles << " poles: double-precision transfer function";
    auto tf = impulse;
    tf_filter(hb, ha, tf);
    EXPECT_FALSE(std::isfinite(tf.back()) && std::abs(tf.back()) < 1.0) << poles;
  }
}

// Reference: zero-phase filtering multiplies a sinusoid by |H(f)|² with no shift, so at a
// Butterworth edge the amplitude halves (−6 dB) and peaks stay where they were.
TEST(Sosfiltfilt, ZeroPhaseMinus6dBAtCutoff) {
  const double fs = 2000.0, fc = 100.0;
  const Sos sos = butterworth(FilterKind::lowpass, 4, 0, fc, fs);
  std::vector<double> x(8000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::cos(2 * kPi * fc * double(i) / fs);
  auto y = x;
  sosfiltfilt(sos, y);
  for (std::size_t i = 2000; i < 6000; ++i) EXPECT_NEAR(y[i], 0.5 * x[i], 1e-6);
}

// Reference: constant and linear signals. With odd-reflection padding and steady-state initial
// conditions, a low-pass leaves a constant unchanged to rounding, and a ramp nearly so (the ramp's
// continuation is exact, only the low-pass's ramp lag cancels between the two passes).
TEST(Sosfiltfilt, EdgesOfConstantAndRampHaveNoTransient) {
  const double fs = 1000.0;
  const Sos sos = butterworth(FilterKind::lowpass, 4, 0, 20, fs);
  std::vector<double> constant(500, 3.25);
  sosfiltfilt(sos, constant);
  for (double v : constant) EXPECT_NEAR(v, 3.25, 1e-10);
  std::vector<double> ramp(3000);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = 0.01 * double(i);
  auto y = ramp;
  sosfiltfilt(sos, y, 600);
  for (std::size_t i = 0; i < ramp.size(); ++i) EXPECT_NEAR(y[i], ramp[i], 1e-3 * 30) << i;
  for (std::size_t i = 1000; i < 2000; ++i) EXPECT_NEAR(y[i], ramp[i], 1e-9);
}

// Reference: a steady sinusoid at a notch's frequency is removed exactly (|H(f0)| = 0), so the
// zero-phase output of pure hum is zero everywhere, edges included, once the padding continues the
// sinusoid (least-squares fit over the reflected stretch: exact for a pure tone). The bound is the
// padding's settling tolerance (the slowest pole decays to 1e-3 over the pad). Reflecting the hum
// instead (even padding) jumps its phase at each end, and the Q = 100 notch rings there with a
// large fraction of the hum's amplitude for ~Q/(π f0) = 0.6 s: the false edge "bursts" of before.
TEST(Sosfiltfilt, NotchedHumHasNoEdgeRingingWhenContinued) {
  for (const double fs : {4000.0, 10000.0}) {
    for (const double f0 : {50.0, 60.0}) {
      Sos sos = butterworth(FilterKind::bandpass, 4, 20, 450, fs);
      sos.sections.push_back(notch(f0, 100, fs));
      sos.sections.push_back(notch(2 * f0, 100, fs));
      std::vector<double> hum(std::size_t(4 * fs));
      for (std::size_t i = 0; i < hum.size(); ++i) {
        const double t = double(i) / fs;
        hum[i] = std::sin(2 * kPi * f0 * t + 0.7) + 0.4 * std::cos(2 * kPi * 2 * f0 * t + 2.0);
      }
      const std::vector<double> tones = {f0, 2 * f0};
      auto continued = hum;
      sosfiltfilt(sos, continued, settling_samples(sos), Padding::even, tones, fs);
      double worst = 0.0;
      for (double v : continued) worst = std::max(worst, std::abs(v));
      EXPECT_LT(worst, 2e-3) << fs << " " << f0;
      auto reflected = hum;
      sosfiltfilt(sos, reflected, settling_samples(sos), Padding::even);
      double edge = 0.0;
      for (std::size_t i = 0; i < std::size_t(0.2 * fs); ++i)
        edge = std::max(edge, std::abs(reflected[i]));
      EXPECT_GT(edge, 0.1) << fs << " " << f0;
    }
  }
}

// Reference: the notch response (b = g[1, −2cos w0, 1]) is exactly zero at f0 and 1 at DC.
TEST(Notch, ZeroAtMainsUnitAtDc) {
  const double fs = 2000.0;
  Sos sos;
  sos.sections.push_back(notch(50, 30, fs));
  EXPECT_LT(sos.magnitude(50, fs), 1e-12);
  EXPECT_NEAR(sos.magnitude(0, fs), 1.0, 1e-12);
  EXPECT_NEAR(sos.magnitude(fs / 2, fs), 1.0, 1e-12);
  EXPECT_GT(sos.magnitude(150, fs), 0.99);
}

TEST(Butterworth, ImpossibleBandsAreInputErrors) {
  EXPECT_THROW(butterworth(FilterKind::bandpass, 4, 20, 600, 1000), core::InputError);
  EXPECT_THROW(butterworth(FilterKind::bandpass, 3, 20, 200, 1000), core::InputError);
  EXPECT_THROW(butterworth(FilterKind::bandpass, 4, 300, 200, 1000), core::InputError);
  EXPECT_THROW(butterworth(FilterKind::lowpass, 2, 0, 0, 1000), core::InputError);
  try {
    butterworth(FilterKind::bandpass, 4, 20, 450, 500, "--band");
    FAIL();
  } catch (const core::InputError& e) {
    EXPECT_EQ(e.field(), "--band");
    EXPECT_NE(std::string(e.what()).find("Nyquist"), std::string::npos) << e.what();
  }
}

// Reference: a straight line plus a constant is removed exactly by least squares.
TEST(Detrend, RemovesDcAndLinearDrift) {
  std::vector<double> x(1001);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 5.0 - 0.003 * double(i);
  remove_linear_trend(x);
  for (double v : x) EXPECT_NEAR(v, 0.0, 1e-12);
}

}  // namespace
}  // namespace scincus::emg
