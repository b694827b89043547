#pragma once
// A third EMG construction, unlike emg/synth and tests/emg/independent_emg.hpp, for checking that
// onset accuracy does not rest on either generator's burst shape:
//   - the carrier is white noise through a difference of two moving averages (a crude FIR
//     band-pass, edges drawn per burst around 30–60 Hz and 200–400 Hz), not a Butterworth band
//     or a resonator;
//   - the amplitude rises LINEARLY over 0–10 ms and falls linearly over 5–15 ms (asymmetric, and
//     a different length and shape than the other generators' raised cosines);
//   - plateau amplitudes gamma-distributed (shape 8), durations 60–300 ms, gaps 150–500 ms;
//   - the baseline is white noise plus a coloured (AR(1), pole 0.95) share, a single 50 Hz line
//     and no ECG; the default sampling rate is 2 kHz.
// Truth: the onset is the first sample whose amplitude is above zero, the offset the sample after
// the last; the rise of each burst is kept so errors can be split by it. SNR = the plateau's power
// over the baseline's power (white plus coloured), full band, at the mean amplitude.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/burst.hpp"
#include "core/signal.hpp"

namespace scincus::testing {

struct RampedEmgOptions {
  unsigned seed = 7;
  double fs_hz = 2000.0;
  double duration_s = 30.0;
  int channels = 6;
  double snr_db = 10.0;
  double max_rise_s = 0.010;  // rises drawn uniformly in [0, max_rise_s]
  double hum_sd = 2.0;        // 50 Hz line amplitude / baseline SD, 0 = none
};

struct RampedEmg {
  core::EmgRecording recording;
  core::BurstTable truth;
  std::vector<double> rise_s;  // one per truth burst
};

inline RampedEmg make_ramped_emg(const RampedEmgOptions& o) {
  constexpr double pi = std::numbers::pi;
  std::mt19937 engine(o.seed);  // 32-bit engine: draws differ from the other generators'
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::gamma_distribution<double> gamma(8.0, 1.0 / 8.0);  // mean 1
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * uniform(engine); };
  const std::size_t n = std::size_t(std::lround(o.duration_s * o.fs_hz));
  RampedEmg out;
  out.recording.fs_hz = o.fs_hz;
  out.recording.samples.resize(o.channels, Eigen::Index(n));
  for (int c = 0; c < o.channels; ++c) {
    core::EmgChannel channel;
    channel.name = std::string("r").append(std::to_string(c + 1));
    out.recording.channels.push_back(channel);
  }
  const double plateau = std::pow(10.0, o.snr_db / 20.0);
  for (int c = 0; c < o.channels; ++c) {
    // Baseline of unit power: white (power 0.7) plus AR(1) coloured noise (power 0.3).
    std::vector<double> x(n);
    const double pole = 0.95, colour_gain = std::sqrt(0.3 * (1 - pole * pole));
    double colour = 0.0;
    const double hum_phase = between(0, 2 * pi);
    for (std::size_t i = 0; i < n; ++i) {
      colour = pole * colour + colour_gain * gauss(engine);
      x[i] = std::sqrt(0.7) * gauss(engine) + colour +
             o.hum_sd * std::sin(2 * pi * 50.0 * double(i) / o.fs_hz + hum_phase);
    }
    double t = between(1.0, 1.4);
    while (true) {
      const double duration = between(0.060, 0.300);
      if (t + duration > o.duration_s - 0.3) break;
      const double rise = between(0.0, o.max_rise_s), fall = between(0.005, 0.015);
      const double amplitude = plateau * gamma(engine);
      // Carrier: moving average over `a` samples minus one over `b`, scaled to unit power: a
      // band from about fs/(2b) to fs/(2a), drawn so its power lies mostly within 30–400 Hz
      // (surface EMG's), whatever the sampling rate.
      const int a = std::max(2, int(std::lround(o.fs_hz / between(400.0, 800.0))));
      const int b = std::max(a + 2, int(std::lround(o.fs_hz / between(60.0, 120.0))));
      const double gain = 1.0 / std::sqrt(1.0 / a - 1.0 / b);  // (1/a − 1/b) = its power
      std::vector<double> e(std::size_t(b), 0.0);
      for (double& v : e) v = gauss(engine);
      const std::size_t first = std::size_t(std::ceil(t * o.fs_hz));
      const std::size_t last = std::size_t(std::floor((t + duration) * o.fs_hz));
      std::size_t head = 0;
      for (std::size_t i = first; i < last && i < n; ++i) {
        e[head] = gauss(engine);
        double short_sum = 0.0, long_sum = 0.0;
        for (int k = 0; k < b; ++k) {
          const double v = e[(head + std::size_t(b) - std::size_t(k)) % std::size_t(b)];
          long_sum += v;
          if (k < a) short_sum += v;
        }
        head = (head + 1) % std::size_t(b);
        const double carrier = gain * (short_sum / a - long_sum / b);
        const double since = double(i) / o.fs_hz - t, until = t + duration - double(i) / o.fs_hz;
        const double shape =
            std::min({1.0, rise > 0 ? since / rise : 1.0, std::max(0.0, until / fall)});
        x[i] += amplitude * std::max(0.0, shape) * carrier;
      }
      core::Burst truth;
      truth.channel = c;
      truth.onset_s = double(first) / o.fs_hz;  // first sample with amplitude above zero
      truth.offset_s = double(last) / o.fs_hz;
      truth.duration_s = truth.offset_s - truth.onset_s;
      out.truth.push_back(truth);
      out.rise_s.push_back(rise);
      t += duration + between(0.150, 0.500);
    }
    for (std::size_t i = 0; i < n; ++i) out.recording.samples(c, Eigen::Index(i)) = x[i];
  }
  return out;
}

}  // namespace scincus::testing
