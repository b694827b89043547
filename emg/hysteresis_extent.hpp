#pragma once
// Hysteresis for weak bursts (Canny 1986, IEEE PAMI 8:679, "hysteresis thresholding": a weak
// response is kept where it is connected to a strong one). The 50 Hz detection envelope of a burst
// whose mean lies just under the threshold rest mean + h·SD crosses it only in pieces of 10–30 ms
// (its SD is a quarter of its mean: on the ramped and coherent constructions at 3 dB, 30 of the 43
// missed bursts had runs of ≥ 10 ms whose merged extent stayed under min_duration_ms; docs/emg.md).
// Such a run is evidence of activity; how long the activity lasts is better read on a statistic
// with less variance: the RMS over min_duration_ms (the energy detector for a variance increase
// lasting at least that long, Gaussian signal model), above a lower threshold. The extent is the
// run of that RMS above rest mean + (h − hysteresis_margin_sd)·SD containing the short run.
#include <cstddef>
#include <optional>
#include <span>

#include "emg/bursts.hpp"

namespace scincus::emg {

// The lower threshold: h − hysteresis_margin_sd rest SDs of the RMS (3 at the default h = 4). A
// fixed margin, not a fraction of h, so that a study raising h to exclude weak activity (BioSPPy's
// emg_1 at h = 20) keeps excluding it. At rest (60 s records with hum, ECG or a coloured
// baseline) the false bursts go from 0.09 to 0.25 per channel-minute, about 1 per 500 bursts at
// these constructions' rates (docs/emg.md, "Missed bursts at 3 dB").
inline constexpr double hysteresis_margin_sd = 1.0;
// The level the edges of a kept extent are walked on to (rest mean + 1 SD of the RMS): the lower
// threshold is crossed anywhere on a burst whose RMS barely exceeds it, up to ~50 ms after its
// onset (the coherent construction at 3 dB), beyond refinement's ±refine_window_ms.
inline constexpr double edge_sd = 1.0;

class HysteresisExtent {
 public:
  // filtered: the band-passed channel; [rest_start, rest_end): its rest window; window: the RMS
  // window (samples, min_duration); h: the detector's h.
  HysteresisExtent(std::span<const double> filtered, std::size_t rest_start, std::size_t rest_end,
                   std::size_t window, double h);
  // The run of the moving RMS above the lower threshold around its highest point within `run`,
  // joined with `run` and walked on to the edge level; none where that run is shorter than the
  // window (min_duration) or the RMS never reaches the lower threshold within `run`.
  std::optional<Interval> extent(Interval run) const;

 private:
  double sum_at(std::size_t centre) const;  // sum of squares over the window centred there
  // The same from the sum at centre − 1 (after) or centre + 1 (before), sliding where both windows
  // lie whole within the record.
  double sum_after(std::size_t centre, double previous) const;
  double sum_before(std::size_t centre, double next) const;
  // The first centre (walking back from `from`) / one past the last (walking on) whose window's
  // sum of squares stays above level_sq.
  std::size_t walk_back(std::size_t from, double level_sq) const;
  std::size_t walk_on(std::size_t from, double level_sq) const;
  std::span<const double> x_;
  std::size_t window_, half_;
  // The lower threshold and the edge level on the RMS, squared, times the window's length.
  double low_sq_ = 0.0, edge_sq_ = 0.0;
};

}  // namespace scincus::emg
