#pragma once
// A second hearing for candidates the ECG rule rejects. The rule (BurstOptions::spike_reject_hz)
// keeps a candidate only where its power above 100 Hz is twice the rest's there. A weak burst
// whose carrier lies mostly below 100 Hz (surface EMG's spectrum peaks at 50–150 Hz) fails it
// however clearly it stands out in-band. On the independent construction with lognormal
// amplitudes of log-SD 0.5 and no ECG, 65 of 2041 bursts at 3 dB were missed. 54 of those are
// bursts an energy detector told where each burst is finds (docs/emg.md, "Low-frequency bursts").
//
// Such a candidate is a burst when it passes three tests, each against the channel's rest:
//   1. In-band, over its own length L. Its mean square must exceed the level where no burst was
//      found by the chi-square quantile at the normal tail of h. The chi-square has the rest's
//      effective degrees of freedom, ν(L) = L / Σ_{|k|<L} (1 − |k|/L) ρ(k)², ρ the rest's
//      autocorrelation (Bartlett's variance of a mean square, as a Satterthwaite chi-square).
//      The quantile is Wilson and Hilferty's (1931) cube-root approximation. A Gaussian tail
//      (LongWindowEnergy::significant) is too lax where the rest is coloured: a low-frequency
//      baseline of few degrees of freedom has a long right tail. With a Gaussian tail here, the
//      ramped construction's rest records gave 27 false bursts in 30 channel-minutes, against 8.
//   2. Above spike_reject_hz, over L. Its mean square must rise high_band_z SDs above the rest's
//      (a Gaussian SD from the rest's high-band autocovariance): a rise, not twice the power.
//   3. The spectrum's shape. Its rise above spike_reject_hz, relative to the rest's power there,
//      must be at least shape_ratio times its relative rise in-band. EMG's spectrum reaches
//      above 100 Hz; a QRS complex puts a few per cent of its power there. Without this test
//      the rest records with ECG gave 270 false bursts in 20 channel-minutes.
#include <cstddef>
#include <span>
#include <vector>

#include "emg/bursts.hpp"
#include "emg/filters.hpp"

namespace scincus::emg {

inline constexpr double high_band_z = 3.0;
inline constexpr double shape_ratio = 0.25;

class LowFrequencyBurstTest {
 public:
  // filtered: the band-passed channel; [rest_start, rest_end): its rest window; level: the
  // in-band mean square where no burst was found (LongWindowEnergy::level). Uses
  // options.spike_reject_hz (> 0) and options.h.
  LowFrequencyBurstTest(std::span<const double> filtered, std::size_t rest_start,
                        std::size_t rest_end, double level, double fs_hz,
                        const BurstOptions& options);

  // Steps 1–3 below, in order.
  bool accepts(std::span<const double> filtered, const Interval& candidate) const;

  // Step 1's bar for a candidate of `length` samples: the level times the chi-square quantile
  // over ν (0 where the rest is flat).
  double in_band_threshold(double length) const;

 private:
  double h_ = 0.0, level_ = 0.0;
  std::vector<double> rho_;       // in-band autocorrelation of the rest, lags 0 … 100 ms
  Sos highpass_;                  // at spike_reject_hz, as the ECG rule's
  std::size_t lead_ = 0;          // samples the high-pass runs before a stretch
  double rest_high_ = 0.0;        // the rest's mean square above spike_reject_hz
  std::vector<double> high_cov_;  // its autocovariance there, lags 0 … 20 ms
};

}  // namespace scincus::emg
