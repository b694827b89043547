// The hysteresis rule for weak bursts (emg/hysteresis_extent.hpp): what it finds on a constructed
// signal, and what it costs at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "emg/bursts.hpp"
#include "emg/hysteresis_extent.hpp"
#include "tests/emg/independent_emg.hpp"
#include "tests/emg/ramped_emg.hpp"

namespace scincus::emg {
namespace {

// Constructed: white noise of SD 1 with 150 ms at SD 1.6 (2.6× the power) from sample 10000. A
// 10-sample run inside it grows to the whole segment, within the RMS window's half-width (the
// edges are then refinement's); a run in the rest finds no extent.
TEST(HysteresisExtent, GrowsAShortRunToItsBurst) {
  const double fs = 4000.0;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> x(20000);
  const std::size_t on = 10000, off = 10600;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = gauss(rng) * (i >= on && i < off ? 1.6 : 1.0);
  const std::size_t window = std::size_t(0.030 * fs);
  const HysteresisExtent hysteresis(x, 0, 4000, window, 4.0);
  const auto extent = hysteresis.extent({10300, 10310});
  ASSERT_TRUE(extent.has_value());
  EXPECT_NEAR(double(extent->onset), double(on), double(window));
  EXPECT_NEAR(double(extent->offset), double(off), double(window));
  EXPECT_FALSE(hysteresis.extent({5000, 5010}).has_value());
}

// Rest only, 60 s per record, seeds 1–5: the ramped construction's coloured baseline with 50 Hz
// hum (6 channels) and the independent one's baseline with hum, drift and ECG (4 channels),
// default settings. The envelope threshold alone gave 0.09 false bursts per channel-minute on these
// and the coherent construction's baseline; with hysteresis 0.25; with the long window as well
// 0.26 (13 in 50 channel-minutes). Bound: 1 per channel-minute, under 1 per 100 bursts at these
// constructions' 115–150 bursts per channel-minute.
TEST(HysteresisExtent, FalseBurstsAtRestStayRare) {
  int false_bursts = 0;
  double minutes = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    testing::RampedEmgOptions r;
    r.fs_hz = 4000.0;
    r.seed = seed;
    r.duration_s = 60.0;
    r.snr_db = -300.0;  // bursts of zero amplitude: baseline and hum only
    testing::IndependentEmgOptions i;
    i.seed = seed;
    i.snr_db = 3.0;
    i.channels = 4;
    i.duration_s = 60.0;
    i.lead_rest_s = 61.0;  // no burst
    for (const auto& recording :
         {testing::make_ramped_emg(r).recording, testing::make_independent_emg(i).recording}) {
      false_bursts += int(analyze_emg(recording, BurstOptions{}).bursts().size());
      minutes +=
          recording.channel_count() * double(recording.sample_count()) / recording.fs_hz / 60.0;
    }
  }
  std::printf("[ rest ] %d false bursts in %.0f channel-minutes (%.2f per minute)\n", false_bursts,
              minutes, false_bursts / minutes);
  EXPECT_LE(false_bursts, minutes);
}

}  // namespace
}  // namespace scincus::emg
