#include "emg/bursts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "emg/envelope.hpp"
#include "emg/filters.hpp"
#include "emg/spectra.hpp"

namespace scincus::emg {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::size_t samples_of(double ms, double fs_hz) {
  return std::size_t(std::max(0.0, std::round(ms * 1e-3 * fs_hz)));
}

// The mains frequency and the harmonics the options notch.
std::vector<double> notch_frequencies(double fs_hz, const BurstOptions& options) {
  std::vector<double> result;
  if (options.notch_hz > 0) {
    const int max_multiple = options.notch_harmonics > 0 ? options.notch_harmonics + 1 : 1000;
    for (int k = 1; k <= max_multiple; ++k) {
      const double f = k * options.notch_hz;
      if (f >= 0.98 * fs_hz / 2.0) break;
      if (options.notch_harmonics == 0 && k > 1 && f > options.band_high_hz) break;
      result.push_back(f);
    }
  }
  return result;
}

Sos design_filter(double fs_hz, const BurstOptions& options) {
  Sos sos = butterworth(FilterKind::bandpass, options.order, options.band_low_hz,
                        options.band_high_hz, fs_hz, "--band");
  for (double f : notch_frequencies(fs_hz, options)) {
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
  std::vector<unsigned char> hit;
  std::vector<int> prefix;
};

RestWindow find_rest(const std::vector<double>& filtered, double fs_hz, double time_offset_s,
                     const BurstOptions& options) {
  const std::size_t n = filtered.size();
  RestWindow rest;
  if (!options.rest_auto) {
    const double start = (options.rest_start_s - time_offset_s) * fs_hz;
    const double end = (options.rest_end_s - time_offset_s) * fs_hz;
    const double record_end_s = time_offset_s + double(n) / fs_hz;
    const std::string value =
        core::format_value(options.rest_start_s) + ":" + core::format_value(options.rest_end_s);
    if (start < -0.5 || end > double(n) + 0.5 || !(end > start)) {
      throw core::InputError("", "--rest", value,
                             "a window inside the record (" + core::format_value(time_offset_s) +
                                 " to " + core::format_value(record_end_s) + " s), start < end");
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
  auto intervals = threshold_intervals(fraction, options.bonato_fraction - 1e-12,
                                       samples_of(options.min_duration_ms, fs_hz),
                                       samples_of(options.min_gap_ms, fs_hz));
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

// Maximum-likelihood change point of the variance of a zero-mean signal (the filtered EMG): on one
// side of k the rest variance sigma0² (known from the rest window), on the other a variance
// estimated from the samples. A detector's crossing of a smoothed envelope sits early or late by
// the envelope's smoothing, depending on the SNR; the change point of the raw band-passed signal
// does not (Lidierth-style refinement, here as an exact likelihood maximization over a window).
// rest_first: rest before k (an onset) or after (an offset).
std::size_t change_point(const std::vector<double>& x, std::size_t lo, std::size_t hi,
                         double sigma0_sq, bool rest_first, std::size_t fallback) {
  if (hi <= lo + 4 || !(sigma0_sq > 0)) return fallback;
  // Prefix sums of x² over the window only, indexed from lo.
  thread_local std::vector<double> prefix_sq;
  prefix_sq.assign(hi - lo + 1, 0.0);
  for (std::size_t i = lo; i < hi; ++i) prefix_sq[i - lo + 1] = prefix_sq[i - lo] + x[i] * x[i];
  const double log_s0 = std::log(sigma0_sq);
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_k = fallback;
  for (std::size_t k = lo + 2; k + 2 <= hi; ++k) {
    const double s_before = prefix_sq[k - lo];
    const double s_after = prefix_sq[hi - lo] - prefix_sq[k - lo];
    const double n_before = double(k - lo), n_after = double(hi - k);
    double ll;
    if (rest_first) {
      const double var = std::max(s_after / n_after, 1e-300);
      if (var <= sigma0_sq) continue;
      ll = -0.5 * s_before / sigma0_sq - 0.5 * n_before * log_s0 - 0.5 * n_after * std::log(var);
    } else {
      const double var = std::max(s_before / n_before, 1e-300);
      if (var <= sigma0_sq) continue;
      ll = -0.5 * n_before * std::log(var) - 0.5 * s_after / sigma0_sq - 0.5 * n_after * log_s0;
    }
    if (ll > best) {
      best = ll;
      best_k = k;
    }
  }
  return best_k;
}

// Mean square of x[start, end) after a causal high-pass, run from `lead`
// samples earlier so its start-up transient has died out (power needs no zero phase).
double highband_power(const std::vector<double>& x, std::size_t start, std::size_t end,
                      const Sos& highpass, std::size_t lead) {
  const std::size_t from = start > lead ? start - lead : 0;
  thread_local std::vector<double> segment;
  segment.assign(x.begin() + std::ptrdiff_t(from), x.begin() + std::ptrdiff_t(end));
  sosfilt(highpass, segment);
  double ss = 0.0;
  for (std::size_t i = start - from; i < segment.size(); ++i) ss += segment[i] * segment[i];
  return ss / double(std::max<std::size_t>(1, end - start));
}

// Drops candidates without broadband power (see BurstOptions::spike_reject_hz); returns how many.
int reject_spikes(std::vector<Interval>& intervals, const std::vector<double>& filtered,
                  RestWindow rest, double fs_hz, const BurstOptions& options) {
  if (options.spike_reject_hz <= 0 || intervals.empty()) return 0;
  const Sos highpass =
      butterworth(FilterKind::highpass, 8, options.spike_reject_hz, 0, fs_hz, "spike_reject_hz");
  const std::size_t lead = std::size_t(settling_samples(highpass));
  const double rest_power = highband_power(filtered, rest.start, rest.end, highpass, lead);
  const std::size_t before = intervals.size();
  std::erase_if(intervals, [&](const Interval& iv) {
    return !(highband_power(filtered, iv.onset, iv.offset, highpass, lead) >=
             options.spike_power_ratio * rest_power);
  });
  return int(before - intervals.size());
}

void refine_intervals(std::vector<Interval>& intervals, const std::vector<double>& filtered,
                      RestWindow rest, double fs_hz, const BurstOptions& options) {
  const std::size_t n = filtered.size();
  double rest_sq = 0.0;
  for (std::size_t i = rest.start; i < rest.end; ++i) rest_sq += filtered[i] * filtered[i];
  const double sigma0_sq = rest_sq / double(std::max<std::size_t>(1, rest.end - rest.start));
  const std::size_t w = std::max<std::size_t>(4, samples_of(options.refine_window_ms, fs_hz));
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    auto& iv = intervals[i];
    const std::size_t previous_end = i > 0 ? intervals[i - 1].offset : 0;
    const std::size_t next_start = i + 1 < intervals.size() ? intervals[i + 1].onset : n;
    const std::size_t original_onset = iv.onset, original_offset = iv.offset;
    const std::size_t mid = (original_onset + original_offset) / 2;
    if (original_onset > 0) {
      const std::size_t lo = std::max(previous_end, original_onset > w ? original_onset - w : 0);
      const std::size_t hi = std::min(mid, original_onset + w);
      iv.onset = change_point(filtered, lo, hi, sigma0_sq, true, original_onset);
    }
    if (original_offset < n) {
      const std::size_t lo = std::max(mid, original_offset > w ? original_offset - w : 0);
      const std::size_t hi = std::min(next_start, original_offset + w);
      iv.offset = change_point(filtered, lo, hi, sigma0_sq, false, original_offset);
    }
    if (iv.offset <= iv.onset) {
      iv.onset = original_onset;
      iv.offset = original_offset;
    }
  }
}

}  // namespace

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
  if (o.notch_hz < 0 || (o.notch_hz > 0 && o.notch_hz >= fs_hz / 2)) {
    throw core::InputError(
        "", "--notch", core::format_value(o.notch_hz),
        "0 (none) or a mains frequency below fs/2 = " + core::format_value(fs_hz / 2) + " Hz");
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
                                          std::size_t min_duration, std::size_t min_gap) {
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
    if (!runs.empty() && start - runs.back().offset < min_gap) {
      runs.back().offset = i;
    } else {
      runs.push_back({start, i});
    }
  }
  std::vector<Interval> kept;
  for (const auto& r : runs) {
    if (r.offset - r.onset >= std::max<std::size_t>(1, min_duration)) kept.push_back(r);
  }
  return kept;
}

void filter_channel(std::vector<double>& x, double fs_hz, const BurstOptions& options) {
  if (options.detrend) remove_linear_trend(x);
  const Sos sos = design_filter(fs_hz, options);
  sosfiltfilt(sos, x, settling_samples(sos), Padding::even, notch_frequencies(fs_hz, options),
              fs_hz);
}

namespace {

ChannelBursts detect_filtered(const std::vector<double>& filtered, double fs_hz,
                              double time_offset_s, const BurstOptions& options, int channel_index,
                              Workspace& work) {
  ChannelBursts result;
  result.fs_hz = fs_hz;
  result.rest_auto = options.rest_auto;
  const std::size_t n = filtered.size();
  const RestWindow rest = find_rest(filtered, fs_hz, time_offset_s, options);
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
    intervals = threshold_intervals(processed, result.threshold, min_duration, min_gap);
  }
  result.rejected_spikes = reject_spikes(intervals, filtered, rest, fs_hz, options);
  if (options.refine) refine_intervals(intervals, filtered, rest, fs_hz, options);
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

EmgAnalysis analyze_emg(const core::EmgRecording& recording, const BurstOptions& options) {
  validate(options, recording.fs_hz, double(recording.sample_count()) / recording.fs_hz);
  EmgAnalysis analysis;
  const Sos sos = design_filter(recording.fs_hz, options);
  const int padlen = settling_samples(sos);
  const std::vector<double> hum_hz = notch_frequencies(recording.fs_hz, options);
  Workspace work;
  for (int c = 0; c < recording.channel_count(); ++c) {
    auto start = std::chrono::steady_clock::now();
    std::vector<double>& x = work.filtered;
    x.assign(recording.samples.row(c).data(),
             recording.samples.row(c).data() + recording.sample_count());
    if (options.detrend) remove_linear_trend(x);
    // Even padding (no edge transients on noise), the notched hum continued across the ends.
    sosfiltfilt(sos, x, padlen, Padding::even, hum_hz, recording.fs_hz);
    analysis.filter_s += seconds_since(start);
    start = std::chrono::steady_clock::now();
    ChannelBursts channel =
        detect_filtered(x, recording.fs_hz, recording.time_offset_s, options, c, work);
    analysis.detect_s += seconds_since(start);
    channel.name = c < int(recording.channels.size()) ? recording.channels[std::size_t(c)].name
                                                      : "ch" + std::to_string(c + 1);
    analysis.channels.push_back(std::move(channel));
  }
  return analysis;
}

}  // namespace scincus::emg
