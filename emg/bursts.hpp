#pragma once
// From a multi-channel EMG recording to bursts: filter (band-pass + notch as one cascade of
// sections, zero-phase), condition (envelope, TKEO or Bonato's test function), take the statistics
// of a rest window of that same processed signal, detect (onset, offset) pairs with minimum
// duration and gap rules, and measure each burst on the rectified filtered signal.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/burst.hpp"
#include "core/signal.hpp"
#include "core/termination.hpp"
#include "emg/hum.hpp"

namespace scincus::emg {

enum class Method { threshold, double_threshold, tkeo };
std::string_view to_string(Method method);
bool parse(std::string_view text, Method& method);

enum class EnvelopeKind { rectify, rms, hilbert };
std::string_view to_string(EnvelopeKind kind);
bool parse(std::string_view text, EnvelopeKind& kind);

struct BurstOptions {
  double band_low_hz = 20.0;    // band-pass edges (Butterworth, zero-phase: −6 dB at each edge)
  double band_high_hz = 450.0;  // must be below fs/2
  int order = 4;                // band-pass order (even; 4 = 2nd-order prototype). Cost: ~linear
  bool detrend = true;          // remove DC and linear drift before filtering
  // Mains hum (emg/hum.hpp). auto: each channel's spectrum is examined for lines at 50 or 60 Hz
  // and their harmonics standing hum_detect_ratio above the neighbouring bins; those present are
  // removed and reported (ChannelBursts::hum). none: nothing is examined or removed. 50 | 60: that
  // family is removed (its fundamental always, harmonics where present) whatever the spectrum.
  Mains notch = Mains::detect;
  // subtract: fitted sinusoids over Hann blocks of hum_block_s (no ringing: a burst's own 50 Hz
  // share is spread over the block, not concentrated at its edges). notch: the zero-phase notch
  // cascade below, which spreads a burst's power within f/Q of each notch over ~Q/(π f) around the
  // burst (at Q = 30 with nine notches, 16 ms median onset error; docs/emg.md, hum table).
  HumMethod hum_method = HumMethod::subtract;
  // A line's peak bin over the median of its neighbours (6 dB). Averaging 12 segments, noise bins
  // scatter by ≈ 30 %, so a smooth spectrum stays below ≈ 2.5; a 120 Hz harmonic of 1.2× the
  // noise SD under 10 dB bursts at 35 % duty reaches only ≈ 5–10 in 2 Hz bins.
  double hum_detect_ratio = 4.0;
  double hum_block_s = 2.0;  // Hann block of the sinusoid fit (amplitude followed per block/2)
  int notch_harmonics = 2;   // notch method: harmonics besides the fundamental; 0 = all in band
  double notch_q = 100.0;  // notch method: quality factor (−3 dB bandwidth f/q: 0.5 Hz at 50 Hz)
  Method method = Method::threshold;
  EnvelopeKind envelope = EnvelopeKind::rectify;
  double envelope_hz = 50.0;    // envelope low-pass cutoff (rectify, hilbert; also TKEO)
  double rms_window_ms = 25.0;  // moving-RMS window (envelope = rms)
  double h = 4.0;  // threshold = rest mean + h·rest SD of the processed signal (4, not the usual
                   // 2–3: the 50 Hz detection envelope is wider; refine places the onset)
  double tkeo_h = 8.0;  // the same rule for the TKEO method: |ψ| is heavier-tailed at rest, so a
                        // higher h gives the same false-alarm rate (docs/emg.md)
  double min_duration_ms = 30.0;  // shortest burst kept (after gaps are merged)
  // Runs above threshold shorter than this are dropped before gaps are merged: noise blips and
  // (through the spike rule, which also judges each run alone) ECG beats next to a burst are not
  // glued onto it. Shorter than min_duration_ms because a weak burst's envelope can cross the
  // threshold in several pieces, none 30 ms long (TKEO at 3 dB; BMC's third burst with TKEO
  // lost its first 58 ms when every piece had to be 30 ms).
  double min_run_ms = 10.0;
  double min_gap_ms = 50.0;  // gaps shorter than this are merged into one burst
  // Long, weak bursts (emg/long_window_energy.hpp): the mean square over this window, h SDs above
  // its level where no burst was found, seeds a burst where neither the envelope nor the
  // hysteresis found one (method threshold only, and only when longer than min_duration_ms,
  // which the hysteresis RMS already averages over). 0 = off. 80 ms, not 100: on seven seeds of the
  // ramped construction at 3 dB it missed 51 of 2402 bursts against 57 (docs/emg.md).
  double long_window_ms = 80.0;
  bool rest_auto = true;      // find the quietest window of rest_window_s automatically
  double rest_start_s = 0.0;  // explicit rest window on the recording's clock (rest_auto false)
  double rest_end_s = 0.0;
  double rest_window_s = 0.5;      // length of the automatic rest window
  double min_rest_s = 0.1;         // a shorter rest window is an error (statistics too noisy)
  double bonato_p = 0.01;          // double threshold: per-sample false-alarm probability at rest
  double bonato_window_ms = 25.0;  // double threshold: window of the sample-count test
  double bonato_fraction =
      0.25;  // double threshold: fraction of the window above the first threshold
  // ECG rejection: a candidate burst is kept only if the power of the filtered signal above
  // spike_reject_hz within it is at least spike_power_ratio × the rest window's. EMG is
  // broadband; QRS-like spikes put their energy below ~40 Hz, so they raise only the low band.
  double spike_reject_hz = 100.0;  // 0 = off; must lie below band_high_hz
  double spike_power_ratio = 2.0;
  // A candidate of the slower statistics (hysteresis, long window) that the ECG rule rejects is
  // still a burst when it stands out in-band against a chi-square null, rises above
  // spike_reject_hz and has EMG's spectral shape (emg/low_frequency_burst.hpp). Needs the long
  // window (its level) and the ECG rule on.
  bool low_frequency_bursts = true;
  bool refine = true;  // move each onset/offset to the start of its rise (emg/edge_refinement.hpp)
  double refine_window_ms = 40.0;  // search half-width around the detected crossing
  bool median_frequency = true;    // Welch median frequency of each burst (FFTW)
  int psd_segment = 256;           // Welch segment length for the per-burst spectra

  template <class V>
  void visit(V& v) {
    v("band_low_hz", band_low_hz, "band-pass low edge, Hz");
    v("band_high_hz", band_high_hz, "band-pass high edge, Hz");
    v("order", order, "band-pass Butterworth order (even)");
    v("detrend", detrend, "remove DC and linear drift first");
    v("notch", notch, "mains hum: auto (found per channel) | none | 50 | 60 (forced)");
    v("hum_method", hum_method, "subtract (fitted sinusoids) | notch");
    v("hum_detect_ratio", hum_detect_ratio, "hum line over its neighbouring bins, at least");
    v("hum_block_s", hum_block_s, "block length of the hum sinusoid fit, s");
    v("notch_harmonics", notch_harmonics,
      "notch method: harmonics notched besides the fundamental (0 = all in band)");
    v("notch_q", notch_q, "notch method: quality factor");
    v("method", method, "threshold | double-threshold | tkeo");
    v("envelope", envelope, "rectify | rms | hilbert");
    v("envelope_hz", envelope_hz, "envelope low-pass cutoff, Hz");
    v("rms_window_ms", rms_window_ms, "moving RMS window, ms");
    v("h", h, "threshold = rest mean + h * rest SD");
    v("tkeo_h", tkeo_h, "h for the TKEO method");
    v("min_duration_ms", min_duration_ms, "shortest burst kept, ms");
    v("min_run_ms", min_run_ms, "shorter runs are dropped before gaps are merged, ms");
    v("min_gap_ms", min_gap_ms, "shorter gaps are merged, ms");
    v("long_window_ms", long_window_ms,
      "window of the mean square that finds long weak bursts (0 = off), ms");
    v("rest_auto", rest_auto, "find the quietest window as rest");
    v("rest_start_s", rest_start_s, "rest window start, s (recording clock)");
    v("rest_end_s", rest_end_s, "rest window end, s (recording clock)");
    v("rest_window_s", rest_window_s, "automatic rest window length, s");
    v("min_rest_s", min_rest_s, "shortest rest window accepted, s");
    v("bonato_p", bonato_p, "double threshold: false-alarm probability per sample");
    v("bonato_window_ms", bonato_window_ms, "double threshold: window, ms");
    v("bonato_fraction", bonato_fraction, "double threshold: fraction of window above threshold");
    v("spike_reject_hz", spike_reject_hz,
      "keep candidates with power above this frequency (0 = off), Hz");
    v("spike_power_ratio", spike_power_ratio, "their power there over the rest window's, at least");
    v("low_frequency_bursts", low_frequency_bursts,
      "give slower-statistic candidates failing that rule a second test (low-frequency EMG)");
    v("refine", refine, "refine onsets/offsets at the maximum-likelihood variance change point");
    v("refine_window_ms", refine_window_ms, "refinement search half-width, ms");
    v("median_frequency", median_frequency, "compute each burst's median frequency");
    v("psd_segment", psd_segment, "Welch segment length for burst spectra, samples");
  }
};

// Rejects impossible settings for this sampling rate and record length, naming the field.
void validate(const BurstOptions& options, double fs_hz, double duration_s);

// What refinement did to one burst's edges.
struct BurstFlags {
  // The variance change point fell on the search bound (the window's edge, or the neighbouring
  // burst): the edge stays at the detector's crossing, which is then the less certain estimate.
  bool onset_at_bound = false;
  bool offset_at_bound = false;
  bool merged = false;  // closer than min_gap to its neighbour after refinement: merged into one
  // Found by hysteresis (emg/hysteresis_extent.hpp): its runs above the threshold were too short
  // for a burst, its extent on the min_duration RMS above h − 1 rest SDs long enough.
  bool hysteresis = false;
  // Found by the long-window mean square (emg/long_window_energy.hpp) alone.
  bool long_window = false;
  // Failed the ECG rule and was kept by the low-frequency test (emg/low_frequency_burst.hpp).
  bool low_frequency = false;
};

struct ChannelBursts {
  std::string name;
  double fs_hz = 0.0;
  double rest_start_s = 0.0;  // the rest window used (trial clock)
  double rest_end_s = 0.0;
  bool rest_auto = true;
  double rest_mean = 0.0;  // of the processed signal in the rest window
  double rest_sd = 0.0;
  double threshold = 0.0;       // rest_mean + h·rest_sd
  double rest_intensity = 0.0;  // mean |filtered| over the rest window (area / duration at rest)
  int rejected_spikes = 0;      // candidates dropped by the ECG rule (spike_reject_hz)
  HumReport hum;                // mains hum examined / removed on this channel
  bool flat = false;            // every sample equal (a dead or disconnected channel): no bursts
  int refined_at_bound = 0;     // onsets/offsets left at the crossing: change point at the bound
  int merged_after_refine = 0;  // pairs closer than min_gap after refinement, merged
  std::vector<std::string> warnings;  // flat channel, rest window clipped, ...
  // converged: detection ran against a rest window (message: bursts, threshold, rest window);
  // poor_fit: a flat channel, where there is nothing to detect (core/termination.hpp).
  core::Termination termination = core::Termination::converged;
  std::string message;
  core::BurstTable bursts;
  std::vector<BurstFlags> flags;  // one per burst
};

struct EmgAnalysis {
  std::vector<ChannelBursts> channels;
  core::BurstTable bursts() const;                         // all channels, channel index set
  std::vector<std::string> warnings() const;               // every channel's warnings, "name: text"
  double filter_s = 0.0, detect_s = 0.0, metrics_s = 0.0;  // per-phase wall time
};

// A sample interval [onset, offset) in samples; offset == size means the burst runs off the end.
struct Interval {
  std::size_t onset = 0;
  std::size_t offset = 0;
};

// Whole samples in `ms` milliseconds at fs_hz, rounded (0 for a negative duration).
std::size_t samples_of(double ms, double fs_hz);

// Runs of x > threshold: runs shorter than min_run (default: min_duration) dropped first, then
// gaps shorter than min_gap merged, then merged intervals shorter than min_duration dropped (all
// in samples). Dropping first keeps a noise blip just before a burst from being glued onto it (an
// onset tens of ms early that refinement's window cannot recover).
std::vector<Interval> threshold_intervals(const std::vector<double>& x, double threshold,
                                          std::size_t min_duration, std::size_t min_gap,
                                          std::optional<std::size_t> min_run = {});

// Conditions one channel in place: detrend, mains hum (examined and removed per options.notch),
// band-pass (with the notch cascade when hum_method = notch). Returns the hum report.
HumReport filter_channel(std::vector<double>& x, double fs_hz, const BurstOptions& options);

// One channel: filtered signal → bursts (times on the trial clock: time_offset_s + i/fs).
ChannelBursts detect_channel(std::vector<double> filtered, double fs_hz, double time_offset_s,
                             const BurstOptions& options, int channel_index = 0);

// The whole recording (filter + detect + metrics per channel).
EmgAnalysis analyze_emg(const core::EmgRecording& recording, const BurstOptions& options);

}  // namespace scincus::emg
