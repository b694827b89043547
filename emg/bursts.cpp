#include "emg/bursts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/thread_scratch.hpp"
#include "emg/edge_refinement.hpp"
#include "emg/envelope.hpp"
#include "emg/filters.hpp"
#include "emg/highband_power.hpp"
#include "emg/hysteresis_extent.hpp"
#include "emg/long_window_energy.hpp"
#include "emg/low_frequency_burst.hpp"
#include "emg/spectra.hpp"

namespace scincus::emg {
namespace {

// Buffers of edge refinement, one set per thread (core/thread_scratch.hpp).
struct EdgeScratch {
  std::vector<double> segment;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The frequencies the notch method notches: the channel's mains fundamental and the harmonics
// the options ask for (none unless hum_method = notch and hum is present or forced).
std::vector<double> notch_frequencies(double fs_hz, const BurstOptions& options,
                                      const HumReport& hum) {
  std::vector<double> result;
  if (options.hum_method == HumMethod::notch && hum.hum_hz) {
    const int max_multiple = options.notch_harmonics > 0 ? options.notch_harmonics + 1 : 1000;
    for (int k = 1; k <= max_multiple; ++k) {
      const double f = k * *hum.hum_hz;
      if (f >= 0.98 * fs_hz / 2.0) break;
      if (options.notch_harmonics == 0 && k > 1 && f > options.band_high_hz) break;
      result.push_back(f);
    }
  }
  return result;
}

HumOptions hum_options(const BurstOptions& options) {
  HumOptions hum;
  hum.mains = options.notch;
  hum.max_hz = options.band_high_hz;
  hum.detect_ratio = options.hum_detect_ratio;
  hum.block_s = options.hum_block_s;
  return hum;
}

Sos design_filter(double fs_hz, const BurstOptions& options, const HumReport& hum = {}) {
  Sos sos = butterworth(FilterKind::bandpass, options.order, options.band_low_hz,
                        options.band_high_hz, fs_hz, "--band");
  for (double f : notch_frequencies(fs_hz, options, hum)) {
    sos.sections.push_back(notch(f, options.notch_q, fs_hz));
  }
  return sos;
}

struct RestWindow {
  std::size_t start = 0, end = 0;
};

// Record-sized scratch arrays, reused from channel to channel: on long records a fresh array per
// channel and stage cost more in page faults than the arithmetic (60 s at 10 kHz: 3x the CPU time).
struct Workspace {
  std::vector<double> filtered, processed, fraction;
  std::vector<double> conditioned;  // before the band-pass (refinement's one-sided passes)
  std::vector<unsigned char> hit;
  std::vector<int> prefix;
};

RestWindow find_rest(const std::vector<double>& filtered, double fs_hz, double time_offset_s,
                     const BurstOptions& options, std::vector<std::string>& warnings) {
  const std::size_t n = filtered.size();
  RestWindow rest;
  if (!options.rest_auto) {
    double start = (options.rest_start_s - time_offset_s) * fs_hz;
    double end = (options.rest_end_s - time_offset_s) * fs_hz;
    const double record_end_s = time_offset_s + double(n) / fs_hz;
    const std::string value =
        core::format_value(options.rest_start_s) + ":" + core::format_value(options.rest_end_s);
    const std::string record = "the record (" + core::format_value(time_offset_s) + " to " +
                               core::format_value(record_end_s) + " s)";
    if (!(end > start) || end <= 0.0 || start >= double(n)) {
      throw core::InputError("", "--rest", value,
                             "a window overlapping " + record + ", start < end");
    }
    // A window reaching past either end (--rest 0:0.2 on a record whose first sample is at
    // 0.001 s) is clipped to the record, with a note; what remains must still be long enough.
    if (start < -0.5 || end > double(n) + 0.5) {
      start = std::max(start, 0.0);
      end = std::min(end, double(n));
      warnings.push_back("rest window " + value + " s reaches outside " + record + ": clipped to " +
                         core::format_value(time_offset_s + start / fs_hz) + ":" +
                         core::format_value(time_offset_s + end / fs_hz) + " s");
    }
    if ((end - start) / fs_hz < options.min_rest_s - 1e-12) {
      throw core::InputError("", "--rest", value,
                             "a rest window of at least " + core::format_value(options.min_rest_s) +
                                 " s (min_rest_s): shorter rest statistics are too noisy");
    }
    rest.start = std::size_t(std::max(0.0, std::round(start)));
    rest.end = std::min(n, std::size_t(std::round(end)));
    return rest;
  }
  const std::size_t window = std::size_t(std::round(options.rest_window_s * fs_hz));
  if (window > n || window < 2) {
    throw core::InputError("", "--rest", "auto",
                           "a record longer than the automatic rest window (" +
                               core::format_value(options.rest_window_s) + " s; the record is " +
                               core::format_value(double(n) / fs_hz) +
                               " s): give --rest START:END");
  }
  // Mean |x| over windows starting every window/8 samples: sums of blocks of `step` samples, then
  // a sliding sum of 8 blocks (no n-sized scratch array).
  const std::size_t step = std::max<std::size_t>(1, window / 8);
  const std::size_t blocks_per_window = window / step;
  std::vector<double> block(n / step, 0.0);
  for (std::size_t b = 0; b < block.size(); ++b) {
    double sum = 0.0;
    for (std::size_t i = b * step; i < (b + 1) * step; ++i) sum += std::abs(filtered[i]);
    block[b] = sum;
  }
  double best = std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t b = 0; b < block.size(); ++b) {
    sum += block[b];
    if (b >= blocks_per_window) sum -= block[b - blocks_per_window];
    if (b + 1 >= blocks_per_window && sum < best) {
      best = sum;
      rest.start = (b + 1 - blocks_per_window) * step;
    }
  }
  if (rest.start + window > n) rest.start = n - window;
  rest.end = rest.start + window;
  return rest;
}

void mean_sd(const std::vector<double>& x, RestWindow rest, double& mean, double& sd) {
  double sum = 0.0;
  for (std::size_t i = rest.start; i < rest.end; ++i) sum += x[i];
  const double count = double(rest.end - rest.start);
  mean = sum / count;
  double ss = 0.0;
  for (std::size_t i = rest.start; i < rest.end; ++i) ss += (x[i] - mean) * (x[i] - mean);
  sd = std::sqrt(ss / std::max(1.0, count - 1.0));
}

void envelope_of(const std::vector<double>& x, double fs_hz, const BurstOptions& options,
                 std::vector<double>& out) {
  switch (options.envelope) {
    case EnvelopeKind::rms:
      out = moving_rms(x, std::max(1, int(samples_of(options.rms_window_ms, fs_hz))));
      return;
    case EnvelopeKind::hilbert:
      out = hilbert_envelope(x);
      lowpass_in_place(out, fs_hz, options.envelope_hz);
      return;
    case EnvelopeKind::rectify:
    default:
      out.resize(x.size());
      for (std::size_t i = 0; i < x.size(); ++i) out[i] = std::abs(x[i]);
      lowpass_in_place(out, fs_hz, options.envelope_hz);  // = rectify_lowpass, in the workspace
  }
}

// Bonato et al. (1998): g[k] = (x[k−1]² + x[k]²)/σ², a hit when g > ζ with ζ from the chi-square(2)
// tail, P(g > ζ) = exp(−ζ/2) = p at rest; a burst where at least a fraction of a window's samples
// are hits. Onsets and offsets are then moved to the first (last) hit of a dense run of hits, so
// the window's width does not bias them.
std::vector<Interval> bonato_intervals(const std::vector<double>& x, double sigma2, double fs_hz,
                                       const BurstOptions& options, double& zeta, Workspace& work) {
  const std::size_t n = x.size();
  zeta = -2.0 * std::log(options.bonato_p);
  auto& hit = work.hit;
  hit.assign(n, 0);
  for (std::size_t k = 1; k < n; ++k) {
    hit[k] = (x[k - 1] * x[k - 1] + x[k] * x[k]) > zeta * sigma2;
  }
  auto& prefix = work.prefix;
  prefix.resize(n + 1);
  prefix[0] = 0;
  for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + hit[k];
  auto hits = [&](std::ptrdiff_t lo, std::ptrdiff_t hi) {  // in [lo, hi)
    lo = std::clamp<std::ptrdiff_t>(lo, 0, std::ptrdiff_t(n));
    hi = std::clamp<std::ptrdiff_t>(hi, 0, std::ptrdiff_t(n));
    return hi > lo ? prefix[std::size_t(hi)] - prefix[std::size_t(lo)] : 0;
  };
  const std::ptrdiff_t m =
      std::max<std::ptrdiff_t>(2, std::ptrdiff_t(samples_of(options.bonato_window_ms, fs_hz)));
  auto& fraction = work.fraction;
  fraction.resize(n);
  for (std::ptrdiff_t k = 0; k < std::ptrdiff_t(n); ++k) {
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, k - m / 2);
    const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(std::ptrdiff_t(n), k - m / 2 + m);
    fraction[std::size_t(k)] = double(hits(lo, hi)) / double(hi - lo);
  }
  // Gaps are merged by the caller, after the spike rule has seen each run alone.
  auto intervals = threshold_intervals(fraction, options.bonato_fraction - 1e-12,
                                       samples_of(options.min_run_ms, fs_hz), 0);
  const std::ptrdiff_t run = std::max<std::ptrdiff_t>(2, m / 5);
  for (auto& interval : intervals) {
    const std::ptrdiff_t on = std::ptrdiff_t(interval.onset), off = std::ptrdiff_t(interval.offset);
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, on - m); j <= on + m && j < off; ++j) {
      if (hit[std::size_t(j)] && 2 * hits(j, j + run) >= run) {
        interval.onset = std::size_t(j);
        break;
      }
    }
    for (std::ptrdiff_t j = std::min<std::ptrdiff_t>(std::ptrdiff_t(n) - 1, off + m);
         j >= off - m && j > std::ptrdiff_t(interval.onset); --j) {
      if (hit[std::size_t(j)] && 2 * hits(j - run + 1, j + 1) >= run) {
        interval.offset = std::size_t(j + 1);
        break;
      }
    }
  }
  return intervals;
}

// Drops candidates without broadband power (see BurstOptions::spike_reject_hz), into `rejected`
// when given; returns how many.
int reject_spikes(std::vector<Interval>& intervals, const std::vector<double>& filtered,
                  RestWindow rest, double fs_hz, const BurstOptions& options,
                  std::vector<Interval>* rejected = nullptr) {
  if (options.spike_reject_hz <= 0 || intervals.empty()) return 0;
  const Sos highpass =
      butterworth(FilterKind::highpass, 8, options.spike_reject_hz, 0, fs_hz, "spike_reject_hz");
  const std::size_t lead = std::size_t(settling_samples(highpass));
  const double rest_power = highband_power(filtered, rest.start, rest.end, highpass, lead);
  const std::size_t before = intervals.size();
  std::erase_if(intervals, [&](const Interval& iv) {
    if (highband_power(filtered, iv.onset, iv.offset, highpass, lead) >=
        options.spike_power_ratio * rest_power) {
      return false;
    }
    if (rejected) rejected->push_back(iv);
    return true;
  });
  return int(before - intervals.size());
}

// The signal refinement reads: the conditioned record (detrended, hum subtracted) with the
// band-pass to run one-sided over each edge's window (emg/edge_refinement.hpp), or, without one,
// the zero-phase filtered signal itself.
struct OneSidedBand {
  const std::vector<double>* conditioned = nullptr;
  const Sos* band = nullptr;
  const RiseModel* rises = nullptr;  // of band at this rate
};

// Moves each onset/offset to the variance change point within ±refine_window_ms, never past the
// neighbouring bursts (the previous one's refined offset, the next one's detected onset) nor past
// the burst's own middle. An edge whose change point falls on the search bound stays at the
// crossing and is flagged. Onsets are read on the causal pass, offsets on the anti-causal one.
void refine_intervals(std::vector<Interval>& intervals, std::vector<BurstFlags>& flags,
                      const std::vector<double>& filtered, RestWindow rest, double fs_hz,
                      const BurstOptions& options, OneSidedBand one_sided) {
  const std::size_t n = filtered.size();
  const bool passes = one_sided.conditioned && one_sided.band && one_sided.rises;
  // Lead-in of each pass: the start-up transient down to 1 % in amplitude (1e-4 in power).
  const std::size_t lead = passes ? std::size_t(settling_samples(*one_sided.band, 1e-2)) : 0;
  std::vector<double>& segment = core::thread_scratch<EdgeScratch>().segment;
  // The samples [lo, hi) of the signal an edge is read on.
  auto window = [&](std::size_t lo, std::size_t hi, PassDirection direction) {
    if (!passes) return std::span<const double>(filtered.data() + lo, hi - lo);
    one_sided_pass(*one_sided.conditioned, lo, hi, *one_sided.band, lead, direction, segment);
    return std::span<const double>(segment);
  };
  double rest_sq = 0.0;
  for (double v : window(rest.start, rest.end, PassDirection::causal)) rest_sq += v * v;
  const double sigma0_sq = rest_sq / double(std::max<std::size_t>(1, rest.end - rest.start));
  const std::size_t w = std::max<std::size_t>(4, samples_of(options.refine_window_ms, fs_hz));
  const std::size_t block = std::max<std::size_t>(1, samples_of(rise_block_ms, fs_hz));
  auto edge = [&](std::size_t lo, std::size_t hi, bool onset, std::size_t fallback, bool& bound) {
    bound = false;
    if (hi <= lo + 4) return fallback;
    const auto x = window(lo, hi, onset ? PassDirection::causal : PassDirection::anticausal);
    std::size_t k = variance_change_point(x, sigma0_sq, onset, bound, block);
    if (k == no_change_point || bound) return fallback;
    if (!passes) return lo + k;
    const std::size_t start = ramp_start(x, sigma0_sq, onset, k, *one_sided.rises);
    // A rise reaching the window's first candidate may begin beyond it: flagged like a step there.
    if (onset ? start <= 2 : start + 2 >= x.size()) {
      bound = true;
      return fallback;
    }
    return lo + start;
  };
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    auto& iv = intervals[i];
    const std::size_t previous_end = i > 0 ? intervals[i - 1].offset : 0;
    const std::size_t next_start = i + 1 < intervals.size() ? intervals[i + 1].onset : n;
    const std::size_t original_onset = iv.onset, original_offset = iv.offset;
    const std::size_t mid = (original_onset + original_offset) / 2;
    bool onset_bound = false, offset_bound = false;
    if (original_onset > 0) {
      const std::size_t lo = std::max(previous_end, original_onset > w ? original_onset - w : 0);
      const std::size_t hi = std::min(mid, original_onset + w);
      iv.onset = edge(lo, hi, true, original_onset, onset_bound);
    }
    if (original_offset < n) {
      const std::size_t lo = std::max(mid, original_offset > w ? original_offset - w : 0);
      const std::size_t hi = std::min(next_start, original_offset + w);
      iv.offset = edge(lo, hi, false, original_offset, offset_bound);
    }
    if (iv.offset <= iv.onset) {
      iv.onset = original_onset;
      iv.offset = original_offset;
    }
    flags[i].onset_at_bound = onset_bound;
    flags[i].offset_at_bound = offset_bound;
  }
}

// After refinement two bursts may have moved closer than the merge gap (or overlap): merged into
// one, so that min_gap holds for the output as it did for the detector's runs. Returns how many
// merges were made.
int merge_close(std::vector<Interval>& intervals, std::vector<BurstFlags>& flags,
                std::size_t min_gap) {
  if (intervals.empty()) return 0;
  int merges = 0;
  std::size_t out = 0;
  for (std::size_t i = 1; i < intervals.size(); ++i) {
    Interval& last = intervals[out];
    const Interval& next = intervals[i];
    if (next.onset < last.offset + min_gap) {
      last.offset = std::max(last.offset, next.offset);
      flags[out].offset_at_bound = flags[i].offset_at_bound;
      flags[out].merged = true;
      ++merges;
    } else {
      ++out;
      intervals[out] = next;
      flags[out] = flags[i];
    }
  }
  intervals.resize(out + 1);
  flags.resize(out + 1);
  return merges;
}

}  // namespace

std::size_t samples_of(double ms, double fs_hz) {
  return std::size_t(std::max(0.0, std::round(ms * 1e-3 * fs_hz)));
}

std::string_view to_string(Method method) {
  switch (method) {
    case Method::double_threshold:
      return "double-threshold";
    case Method::tkeo:
      return "tkeo";
    default:
      return "threshold";
  }
}
bool parse(std::string_view text, Method& method) {
  if (text == "threshold")
    method = Method::threshold;
  else if (text == "double-threshold" || text == "double_threshold")
    method = Method::double_threshold;
  else if (text == "tkeo")
    method = Method::tkeo;
  else
    return false;
  return true;
}
std::string_view to_string(EnvelopeKind kind) {
  switch (kind) {
    case EnvelopeKind::rms:
      return "rms";
    case EnvelopeKind::hilbert:
      return "hilbert";
    default:
      return "rectify";
  }
}
bool parse(std::string_view text, EnvelopeKind& kind) {
  if (text == "rectify")
    kind = EnvelopeKind::rectify;
  else if (text == "rms")
    kind = EnvelopeKind::rms;
  else if (text == "hilbert")
    kind = EnvelopeKind::hilbert;
  else
    return false;
  return true;
}

void validate(const BurstOptions& o, double fs_hz, double duration_s) {
  auto positive = [](const char* field, double value) {
    if (!(value > 0) || !std::isfinite(value)) {
      throw core::InputError("", field, core::format_value(value), "a positive number");
    }
  };
  positive("sampling rate (--fs)", fs_hz);
  positive("h (--h)", o.h);
  positive("tkeo_h (--h)", o.tkeo_h);
  positive("envelope_hz", o.envelope_hz);
  positive("rms_window_ms", o.rms_window_ms);
  positive("rest_window_s", o.rest_window_s);
  positive("notch_q", o.notch_q);
  positive("bonato_window_ms", o.bonato_window_ms);
  if (o.min_duration_ms < 0 || !std::isfinite(o.min_duration_ms)) {
    throw core::InputError("", "--min-duration-ms", core::format_value(o.min_duration_ms),
                           "a duration >= 0");
  }
  if (o.min_run_ms < 0 || !std::isfinite(o.min_run_ms)) {
    throw core::InputError("", "min_run_ms", core::format_value(o.min_run_ms), "a duration >= 0");
  }
  if (o.long_window_ms < 0 || !std::isfinite(o.long_window_ms)) {
    throw core::InputError("", "long_window_ms", core::format_value(o.long_window_ms),
                           "0 (off) or a window in ms");
  }
  if (o.min_gap_ms < 0 || !std::isfinite(o.min_gap_ms)) {
    throw core::InputError("", "--min-gap-ms", core::format_value(o.min_gap_ms), "a duration >= 0");
  }
  if (!(o.bonato_p > 0 && o.bonato_p < 1)) {
    throw core::InputError("", "bonato_p", core::format_value(o.bonato_p), "between 0 and 1");
  }
  if (!(o.bonato_fraction > 0 && o.bonato_fraction <= 1)) {
    throw core::InputError("", "bonato_fraction", core::format_value(o.bonato_fraction),
                           "in (0, 1]");
  }
  if (o.rest_auto && o.rest_window_s < o.min_rest_s) {
    throw core::InputError("", "rest_window_s", core::format_value(o.rest_window_s),
                           "at least min_rest_s = " + core::format_value(o.min_rest_s) + " s");
  }
  if (o.envelope_hz >= fs_hz / 2) {
    throw core::InputError("", "envelope_hz", core::format_value(o.envelope_hz),
                           "below fs/2 = " + core::format_value(fs_hz / 2) + " Hz");
  }
  const double forced_hz = o.notch == Mains::hz50 ? 50.0 : o.notch == Mains::hz60 ? 60.0 : 0.0;
  if (forced_hz > 0 && forced_hz >= fs_hz / 2) {
    throw core::InputError(
        "", "--notch", std::string(to_string(o.notch)),
        "auto, none, or a mains frequency below fs/2 = " + core::format_value(fs_hz / 2) + " Hz");
  }
  positive("min_rest_s", o.min_rest_s);
  positive("hum_block_s", o.hum_block_s);
  if (!(o.hum_detect_ratio > 1) || !std::isfinite(o.hum_detect_ratio)) {
    throw core::InputError("", "hum_detect_ratio", core::format_value(o.hum_detect_ratio),
                           "a ratio above 1 (a line standing above its neighbouring bins)");
  }
  if (o.notch_harmonics < 0) {
    throw core::InputError("", "notch_harmonics", std::to_string(o.notch_harmonics),
                           "0 (every harmonic in band) or a positive count");
  }
  // Welch segments divide by their length and by the window's power: two samples at least, and a
  // power of two up to 65536 (the per-burst FFT plans are cached by size).
  if (o.psd_segment < 4 || o.psd_segment > 65536) {
    throw core::InputError("", "psd_segment", std::to_string(o.psd_segment),
                           "a Welch segment of 4 to 65536 samples (256 by default)");
  }
  if (!(o.refine_window_ms >= 0) || !std::isfinite(o.refine_window_ms)) {
    throw core::InputError("", "refine_window_ms", core::format_value(o.refine_window_ms),
                           "a half-width >= 0 ms");
  }
  if (!std::isfinite(o.rest_start_s) || !std::isfinite(o.rest_end_s)) {
    throw core::InputError(
        "", "--rest", core::format_value(o.rest_start_s) + ":" + core::format_value(o.rest_end_s),
        "finite start and end times, s");
  }
  (void)design_filter(fs_hz, o);  // band edges against the Nyquist frequency
  if (o.spike_reject_hz < 0 || (o.spike_reject_hz > 0 && o.spike_reject_hz >= o.band_high_hz)) {
    throw core::InputError("", "spike_reject_hz", core::format_value(o.spike_reject_hz),
                           "0 (off) or a frequency below the band's high edge " +
                               core::format_value(o.band_high_hz) + " Hz");
  }
  if (!(o.spike_power_ratio > 0) || !std::isfinite(o.spike_power_ratio)) {
    throw core::InputError("", "spike_power_ratio", core::format_value(o.spike_power_ratio),
                           "a positive number");
  }
  (void)duration_s;
}

std::vector<Interval> threshold_intervals(const std::vector<double>& x, double threshold,
                                          std::size_t min_duration, std::size_t min_gap,
                                          std::optional<std::size_t> min_run) {
  const std::size_t shortest_run = std::max<std::size_t>(1, min_run.value_or(min_duration));
  std::vector<Interval> runs;
  const std::size_t n = x.size();
  std::size_t i = 0;
  while (i < n) {
    if (!(x[i] > threshold)) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < n && x[i] > threshold) ++i;
    if (i - start < shortest_run) continue;  // dropped before merging
    if (!runs.empty() && start - runs.back().offset < min_gap) {
      runs.back().offset = i;
    } else {
      runs.push_back({start, i});
    }
  }
  std::erase_if(runs, [&](const Interval& r) {
    return r.offset - r.onset < std::max<std::size_t>(1, min_duration);
  });
  return runs;
}

HumReport filter_channel(std::vector<double>& x, double fs_hz, const BurstOptions& options) {
  if (options.detrend) remove_linear_trend(x);
  const HumOptions hum_settings = hum_options(options);
  HumReport hum = detect_hum(x, fs_hz, hum_settings);
  if (options.hum_method == HumMethod::subtract) subtract_hum(x, fs_hz, hum_settings, hum);
  const Sos sos = design_filter(fs_hz, options, hum);
  const auto notched = notch_frequencies(fs_hz, options, hum);
  sosfiltfilt(sos, x, settling_samples(sos), Padding::even, notched, fs_hz);
  if (!notched.empty()) hum.removed = true;
  return hum;
}

namespace {

ChannelBursts detect_filtered(const std::vector<double>& filtered, double fs_hz,
                              double time_offset_s, const BurstOptions& options, int channel_index,
                              Workspace& work, OneSidedBand one_sided = {}) {
  ChannelBursts result;
  result.fs_hz = fs_hz;
  result.rest_auto = options.rest_auto;
  const std::size_t n = filtered.size();
  const RestWindow rest = find_rest(filtered, fs_hz, time_offset_s, options, result.warnings);
  result.rest_start_s = time_offset_s + double(rest.start) / fs_hz;
  result.rest_end_s = time_offset_s + double(rest.end) / fs_hz;
  {
    double sum = 0.0;
    for (std::size_t i = rest.start; i < rest.end; ++i) sum += std::abs(filtered[i]);
    result.rest_intensity = sum / double(rest.end - rest.start);
  }
  const std::size_t min_duration = samples_of(options.min_duration_ms, fs_hz);
  const std::size_t min_gap = samples_of(options.min_gap_ms, fs_hz);
  std::vector<Interval> intervals;
  if (options.method == Method::double_threshold) {
    double mean = 0, sd = 0;
    mean_sd(filtered, rest, mean, sd);
    double zeta = 0.0;
    intervals = bonato_intervals(filtered, sd * sd, fs_hz, options, zeta, work);
    result.rest_mean = mean;
    result.rest_sd = sd;
    result.threshold = zeta;
  } else {
    std::vector<double>& processed = work.processed;
    if (options.method == Method::tkeo) {
      // |TKEO| (emg/envelope.hpp's tkeo), written into the workspace.
      const std::size_t count = filtered.size();
      processed.resize(count);
      for (std::size_t i = 1; i + 1 < count; ++i) {
        processed[i] = std::abs(filtered[i] * filtered[i] - filtered[i - 1] * filtered[i + 1]);
      }
      if (count >= 3) {
        processed[0] = processed[1];
        processed[count - 1] = processed[count - 2];
      } else {
        for (std::size_t i = 0; i < count; ++i) processed[i] = filtered[i] * filtered[i];
      }
      if (options.envelope == EnvelopeKind::rms) {
        processed =
            moving_rms(processed, std::max(1, int(samples_of(options.rms_window_ms, fs_hz))));
      } else {
        lowpass_in_place(processed, fs_hz, options.envelope_hz);
      }
    } else {
      envelope_of(filtered, fs_hz, options, processed);
    }
    mean_sd(processed, rest, result.rest_mean, result.rest_sd);
    const double h = options.method == Method::tkeo ? options.tkeo_h : options.h;
    result.threshold = result.rest_mean + h * result.rest_sd;
    intervals =
        threshold_intervals(processed, result.threshold, samples_of(options.min_run_ms, fs_hz), 0);
  }
  // The spike rule judges each run before gaps are merged, so an ECG beat just before a burst is
  // dropped instead of being glued onto it (an onset tens of ms early).
  const bool hysteresis_on = options.method == Method::threshold && min_duration > 1;
  // New bursts only from the slower statistics: one reaching within min_gap of a burst already
  // found would be glued onto it and move its (already refined) onset.
  auto reaches_a_burst = [&](const std::vector<Interval>& bursts, const Interval& candidate) {
    return std::any_of(bursts.begin(), bursts.end(), [&](const Interval& iv) {
      return iv.offset - iv.onset >= min_duration && iv.onset < candidate.offset + min_gap &&
             candidate.onset < iv.offset + min_gap;
    });
  };
  std::vector<Interval> runs, extents, seeds, low_frequency_kept;
  if (hysteresis_on) runs = intervals;
  result.rejected_spikes = reject_spikes(intervals, filtered, rest, fs_hz, options);
  std::vector<BurstFlags> flags(intervals.size());
  auto long_enough = [&] {
    std::vector<Interval> found;
    for (const Interval& iv : intervals)
      if (iv.offset - iv.onset >= min_duration) found.push_back(iv);
    return found;
  };
  const bool long_window_on =
      options.method == Method::threshold && options.long_window_ms > options.min_duration_ms;
  // The second hearing for what the spike rule rejects (emg/low_frequency_burst.hpp), built at
  // its first candidate. Its level is the long window's where the envelope found no burst.
  const bool second_hearing_on =
      long_window_on && options.low_frequency_bursts && options.spike_reject_hz > 0;
  std::vector<Interval> envelope_bursts;
  std::optional<LowFrequencyBurstTest> low_frequency;
  auto second_hearing = [&]() -> const LowFrequencyBurstTest& {
    if (!low_frequency) {
      const LongWindowEnergy background(filtered, rest.start, rest.end,
                                        samples_of(options.long_window_ms, fs_hz), options.h,
                                        envelope_bursts, min_gap);
      low_frequency.emplace(filtered, rest.start, rest.end, background.level(), fs_hz, options);
    }
    return *low_frequency;
  };
  // Candidates from a slower statistic: those passing the spike rule as a whole (or, failing it,
  // the low-frequency test) join the bursts, merged where they come closer than min_gap (the kept
  // ones stay in `more`, for the flags).
  auto add_candidates = [&](std::vector<Interval>& more) {
    if (more.empty()) return;
    std::vector<Interval> failed;
    result.rejected_spikes +=
        reject_spikes(more, filtered, rest, fs_hz, options, second_hearing_on ? &failed : nullptr);
    for (const Interval& iv : failed) {
      if (!second_hearing().accepts(filtered, iv)) continue;
      more.push_back(iv);
      low_frequency_kept.push_back(iv);
      --result.rejected_spikes;
    }
    intervals.insert(intervals.end(), more.begin(), more.end());
    std::sort(intervals.begin(), intervals.end(),
              [](const Interval& a, const Interval& b) { return a.onset < b.onset; });
    flags.assign(intervals.size(), BurstFlags{});
    merge_close(intervals, flags, min_gap);
  };
  merge_close(intervals, flags, min_gap);
  if (second_hearing_on) envelope_bursts = long_enough();
  if (hysteresis_on) {
    // Runs that make no burst (too short once merged, or too weak above spike_reject_hz on their
    // own): their extent on the slower statistic, above the lower threshold
    // (emg/hysteresis_extent.hpp). An extent of min_duration or more is a burst if it passes the
    // spike rule as a whole.
    std::optional<HysteresisExtent> hysteresis;
    std::size_t k = 0;  // intervals and runs are both in time order
    for (const Interval& run : runs) {
      while (k < intervals.size() && intervals[k].offset <= run.onset) ++k;
      if (k < intervals.size() && intervals[k].onset < run.offset &&
          intervals[k].offset - intervals[k].onset >= min_duration) {
        continue;  // part of a burst already
      }
      if (!hysteresis) hysteresis.emplace(filtered, rest.start, rest.end, min_duration, options.h);
      const auto extent = hysteresis->extent(run);
      if (extent && !reaches_a_burst(intervals, *extent)) extents.push_back(*extent);
    }
    add_candidates(extents);
  }
  // Only a window longer than min_duration adds anything: the hysteresis RMS already averages over
  // min_duration (BioSPPy's emg.txt at its documented 500 ms gained a burst outside its activity
  // windows from an 80 ms window).
  std::optional<LongWindowEnergy> energy;
  if (long_window_on) {
    // Long weak bursts that neither statistic above saw (emg/long_window_energy.hpp), judged by
    // the spike rule as a whole like the hysteresis extents.
    energy.emplace(filtered, rest.start, rest.end, samples_of(options.long_window_ms, fs_hz),
                   options.h, long_enough(), min_gap);
    for (const Interval& candidate : energy->candidates()) {
      if (!reaches_a_burst(intervals, candidate)) seeds.push_back(candidate);
    }
    add_candidates(seeds);
  }
  std::erase_if(intervals, [&](const Interval& iv) {
    return iv.offset - iv.onset < std::max<std::size_t>(1, min_duration);
  });
  flags.assign(intervals.size(), BurstFlags{});
  auto overlaps_any = [](const std::vector<Interval>& found, const Interval& iv) {
    return std::any_of(found.begin(), found.end(), [&](const Interval& f) {
      return f.onset < iv.offset && iv.onset < f.offset;
    });
  };
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    flags[i].hysteresis = overlaps_any(extents, intervals[i]);
    flags[i].long_window = overlaps_any(seeds, intervals[i]);
    flags[i].low_frequency = overlaps_any(low_frequency_kept, intervals[i]);
  }
  if (options.refine) {
    refine_intervals(intervals, flags, filtered, rest, fs_hz, options, one_sided);
    result.merged_after_refine = merge_close(intervals, flags, min_gap);
    // A burst found by hysteresis whose refined edges leave less than min_duration is a fragment
    // (the tail of a burst, BMC's record at 0.94 s), not a burst. One found by the long window
    // alone must also stand out over its refined extent (LongWindowEnergy::significant): the
    // 80 ms statistic cannot tell a shorter weak event from a fluctuation of rest (a 38 ms one,
    // 1.7× rest, 66 ms before a burst of the coherent trial at 12 dB, was such a fluctuation).
    std::size_t out = 0;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const std::size_t length = intervals[i].offset - intervals[i].onset;
      const bool long_window_only = flags[i].long_window && !flags[i].hysteresis;
      if (((flags[i].hysteresis || long_window_only) && length < min_duration) ||
          // long_window comes only from seeds, which exist only where energy was built
          (long_window_only && !energy->significant(filtered, intervals[i]))) {
        continue;
      }
      intervals[out] = intervals[i];
      flags[out++] = flags[i];
    }
    intervals.resize(out);
    flags.resize(out);
    for (const auto& f : flags)
      result.refined_at_bound += int(f.onset_at_bound) + f.offset_at_bound;
  }
  result.flags = flags;
  for (const auto& interval : intervals) {
    core::Burst burst;
    burst.channel = channel_index;
    burst.onset_s = time_offset_s + double(interval.onset) / fs_hz;
    burst.offset_s = time_offset_s + double(interval.offset) / fs_hz;
    burst.duration_s = double(interval.offset - interval.onset) / fs_hz;
    double area = 0.0, peak = 0.0;
    for (std::size_t i = interval.onset; i < interval.offset; ++i) {
      const double rectified = std::abs(filtered[i]);
      area += rectified;
      peak = std::max(peak, rectified);
    }
    burst.area = area / fs_hz;
    burst.intensity = burst.duration_s > 0 ? burst.area / burst.duration_s : 0.0;
    burst.normalized_intensity = result.rest_intensity > 0
                                     ? burst.intensity / result.rest_intensity
                                     : std::numeric_limits<double>::quiet_NaN();
    burst.peak = peak;
    if (options.median_frequency) {
      const std::span<const double> segment(filtered.data() + interval.onset,
                                            interval.offset - interval.onset);
      burst.median_frequency_hz = median_frequency(welch_psd(segment, fs_hz, options.psd_segment));
    }
    burst.open = interval.offset >= n;
    burst.open_onset = interval.onset == 0;
    result.bursts.push_back(burst);
  }
  return result;
}

}  // namespace

ChannelBursts detect_channel(std::vector<double> filtered, double fs_hz, double time_offset_s,
                             const BurstOptions& options, int channel_index) {
  Workspace work;
  return detect_filtered(filtered, fs_hz, time_offset_s, options, channel_index, work);
}

core::BurstTable EmgAnalysis::bursts() const {
  core::BurstTable all;
  for (const auto& channel : channels)
    all.insert(all.end(), channel.bursts.begin(), channel.bursts.end());
  return all;
}

std::vector<std::string> EmgAnalysis::warnings() const {
  std::vector<std::string> all;
  for (const auto& channel : channels) {
    for (const auto& w : channel.warnings) all.push_back(channel.name + ": " + w);
  }
  return all;
}

EmgAnalysis analyze_emg(const core::EmgRecording& recording, const BurstOptions& options) {
  validate(options, recording.fs_hz, double(recording.sample_count()) / recording.fs_hz);
  EmgAnalysis analysis;
  const double fs_hz = recording.fs_hz;
  const Sos sos = design_filter(fs_hz, options);
  const int padlen = settling_samples(sos);
  const HumOptions hum_settings = hum_options(options);
  const RiseModel rises = options.refine ? make_rise_model(sos, fs_hz) : RiseModel{};
  Workspace work;
  for (int c = 0; c < recording.channel_count(); ++c) {
    auto start = std::chrono::steady_clock::now();
    const std::string name = c < int(recording.channels.size())
                                 ? recording.channels[std::size_t(c)].name
                                 : "ch" + std::to_string(c + 1);
    std::vector<double>& x = work.filtered;
    x.assign(recording.samples.row(c).data(),
             recording.samples.row(c).data() + recording.sample_count());
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    if (x.empty() || *lo == *hi) {
      // A dead or disconnected channel (pyomeca's unused inputs are all zero): nothing to detect,
      // and the rest statistics would divide by a zero SD. Said, not silently empty.
      ChannelBursts flat;
      flat.name = name;
      flat.fs_hz = fs_hz;
      flat.rest_auto = options.rest_auto;
      flat.flat = true;
      flat.warnings.push_back("flat channel (every sample " +
                              (x.empty() ? std::string("absent") : core::format_value(*lo)) +
                              "): no EMG, no bursts");
      flat.termination = core::Termination::poor_fit;
      flat.message = flat.warnings.back();
      analysis.channels.push_back(std::move(flat));
      continue;
    }
    if (options.detrend) remove_linear_trend(x);
    HumReport hum = detect_hum(x, fs_hz, hum_settings);
    if (options.hum_method == HumMethod::subtract) subtract_hum(x, fs_hz, hum_settings, hum);
    const auto notched = notch_frequencies(fs_hz, options, hum);
    // Refinement's one-sided passes need the record before the band-pass. Not with the notch
    // method: its notches ring for seconds, longer than any pass could lead in.
    const bool one_sided = options.refine && notched.empty();
    if (one_sided) work.conditioned = x;
    if (notched.empty()) {
      // Even padding (no edge transients on noise).
      sosfiltfilt(sos, x, padlen, Padding::even, {}, fs_hz);
    } else {
      // The notch method: the notched hum continued across the ends (no edge ringing).
      const Sos notched_sos = design_filter(fs_hz, options, hum);
      sosfiltfilt(notched_sos, x, settling_samples(notched_sos), Padding::even, notched, fs_hz);
      hum.removed = true;
    }
    analysis.filter_s += seconds_since(start);
    start = std::chrono::steady_clock::now();
    const OneSidedBand band =
        one_sided ? OneSidedBand{&work.conditioned, &sos, &rises} : OneSidedBand{};
    ChannelBursts channel =
        detect_filtered(x, fs_hz, recording.time_offset_s, options, c, work, band);
    analysis.detect_s += seconds_since(start);
    channel.name = name;
    channel.hum = std::move(hum);
    channel.message =
        fmt::format("{} bursts above {:.4g} (rest {:.3f}–{:.3f} s)", channel.bursts.size(),
                    channel.threshold, channel.rest_start_s, channel.rest_end_s);
    analysis.channels.push_back(std::move(channel));
  }
  return analysis;
}

}  // namespace scincus::emg
