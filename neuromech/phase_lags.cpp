#include "neuromech/phase_lags.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "core/phase.hpp"
#include "core/units.hpp"

namespace scincus::neuromech {
namespace {

// The event nearest to t (events ascending); nullopt when there is none.
std::optional<double> nearest(const std::vector<double>& events, double t) {
  if (events.empty()) return std::nullopt;
  auto upper = std::lower_bound(events.begin(), events.end(), t);
  double best = std::numeric_limits<double>::infinity();
  std::optional<double> found;
  for (auto it : {upper, upper == events.begin() ? upper : upper - 1}) {
    if (it == events.end()) continue;
    if (std::abs(*it - t) < best) {
      best = std::abs(*it - t);
      found = *it;
    }
  }
  return found;
}

bool within_fields(const core::Field& field, double s_m) {
  const auto& s = field.positions_s_m;
  return !s.empty() && s_m >= s.front() - 1e-12 && s_m <= s.back() + 1e-12;
}

void summarize(ElectrodeLags& lags, const PhaseLagOptions& options) {
  std::vector<double> onsets, offsets;
  for (const auto& cycle : lags.cycles) {
    onsets.push_back(cycle.lag_cycles);
    if (cycle.offset_lag_cycles) offsets.push_back(*cycle.offset_lag_cycles);
  }
  const auto seed = static_cast<unsigned long long>(options.bootstrap_seed) +
                    static_cast<unsigned long long>(lags.electrode.channel);
  lags.onset_lag = circular_stats(onsets, options.bootstrap_resamples, seed);
  lags.offset_lag = circular_stats(offsets, options.bootstrap_resamples, seed);
}

// Numbers every matched crest by the wave cycle it belongs to (CycleLag::cycle). The crest's
// delay from the reference electrode (the most snout-ward one with maxima) is its electrode's
// mean convexity phase, unwrapped along the body (adjacent electrodes less than half a cycle
// apart, as in wave_speeds.hpp), so jitter of single events never moves a crest to another cycle.
void number_crests(std::vector<ElectrodeLags>& result, const std::vector<Cycle>& cycles,
                   double period_s, double record_start_s) {
  struct Site {
    std::size_t index;
    double s, phase;  // phase: circular mean of t/T of the reference side's crest, cycles
  };
  std::vector<Site> sites;
  std::optional<core::Side> reference_side;
  for (std::size_t e = 0; e < result.size(); ++e) {
    if (result[e].max_convex_times_s.empty()) continue;
    sites.push_back({e, result[e].electrode.s_m, 0.0});
  }
  if (sites.empty()) return;
  std::stable_sort(sites.begin(), sites.end(),
                   [](const Site& a, const Site& b) { return a.s < b.s; });
  reference_side = result[sites.front().index].electrode.side;
  for (auto& site : sites) {
    std::vector<double> phases;
    const bool other_side = result[site.index].electrode.side != *reference_side;
    for (double t : result[site.index].max_convex_times_s) {
      // The other side is maximally convex half a cycle after the reference side's crest.
      phases.push_back(core::wrap_phase(t / period_s - (other_side ? 0.5 : 0.0)));
    }
    site.phase = circular_stats(phases).mean;
  }
  const double reference_phase = sites.front().phase;
  double unwrapped = reference_phase;
  const double origin =
      cycles.empty() ? record_start_s : cycles.front().start_s - cycles.front().index * period_s;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (k > 0) unwrapped += core::wrap_phase(sites[k].phase - sites[k - 1].phase);
    auto& lags = result[sites[k].index];
    const double shift = lags.electrode.side != *reference_side ? 0.5 : 0.0;
    for (auto& cycle : lags.cycles) {
      // Crests since t = 0 at the reference electrode, then the cut cycle holding that crest's
      // mean passage time there.
      const double count = std::round(cycle.t_max_convex_s / period_s - shift - unwrapped);
      const double passage_s = (count + reference_phase) * period_s;
      cycle.cycle = int(std::floor((passage_s - origin) / period_s + 1e-9));
    }
  }
}

}  // namespace

std::vector<Electrode> electrodes_from_recording(const core::EmgRecording& recording,
                                                 const core::TrialMeta& meta,
                                                 const std::string& source) {
  std::vector<Electrode> electrodes;
  for (int c = 0; c < int(recording.channels.size()); ++c) {
    const auto& channel = recording.channels[std::size_t(c)];
    const std::string field = "/emg/channels[" + std::to_string(c) + "] (" + channel.name + ")";
    if (!channel.s_svl) {
      throw core::InputError(source, field + " s_svl", "missing",
                             "an electrode position in SVL (set it in the trial or in the analysis "
                             "config's [[electrodes]])");
    }
    if (!channel.side) {
      throw core::InputError(source, field + " side", "missing",
                             "left or right (set it in the trial or in the analysis config)");
    }
    if (!std::isfinite(meta.svl_m) || meta.svl_m <= 0.0) {
      throw core::InputError(source, "/meta@svl_m", core::format_value(meta.svl_m),
                             "a positive snout-vent length in m, to place the electrodes");
    }
    electrodes.push_back(
        {c, channel.name, *channel.s_svl, meta.svl_to_m(*channel.s_svl), *channel.side});
  }
  return electrodes;
}

namespace {
double circular_mean(const std::vector<double>& cycles) {
  double c = 0.0, s = 0.0;
  for (double x : cycles) {
    c += std::cos(core::kTwoPi * x);
    s += std::sin(core::kTwoPi * x);
  }
  return core::wrap_phase(std::atan2(s, c) / core::kTwoPi);
}
}  // namespace

CircularStats circular_stats(const std::vector<double>& cycles, int resamples,
                             unsigned long long seed) {
  CircularStats stats;
  stats.n = int(cycles.size());
  if (cycles.empty()) return stats;
  stats.mean = circular_mean(cycles);
  if (resamples > 0 && cycles.size() >= 2) {
    std::mt19937_64 rng(seed);
    std::vector<double> draw(cycles.size()), deviations;
    deviations.reserve(std::size_t(resamples));
    for (int b = 0; b < resamples; ++b) {
      // rng() % n: the modulo bias is below n / 2^64, and unlike std::uniform_int_distribution
      // the mapping is the same in every standard library.
      for (double& x : draw) x = cycles[std::size_t(rng() % cycles.size())];
      deviations.push_back(core::wrap_phase(circular_mean(draw) - stats.mean));
    }
    std::sort(deviations.begin(), deviations.end());
    auto quantile = [&](double q) {
      const double position = q * double(deviations.size() - 1);
      const auto lo = std::size_t(std::floor(position));
      const std::size_t hi = std::min(lo + 1, deviations.size() - 1);
      return deviations[lo] + (position - double(lo)) * (deviations[hi] - deviations[lo]);
    };
    stats.ci95_low = stats.mean + quantile(0.025);
    stats.ci95_high = stats.mean + quantile(0.975);
  }
  if (cycles.size() >= 2) {
    double sum2 = 0.0;
    for (double x : cycles) {
      const double d = core::wrap_phase(x - stats.mean);
      sum2 += d * d;
    }
    stats.sd = std::sqrt(sum2 / double(cycles.size() - 1));
  }
  return stats;
}

std::vector<ElectrodeLags> measure_phase_lags(const core::Field& curvature, double period_s,
                                              const std::vector<Electrode>& electrodes,
                                              const core::BurstTable& bursts,
                                              const std::vector<Cycle>& cycles,
                                              const PhaseLagOptions& options) {
  if (!(options.bootstrap_resamples >= 0 && options.bootstrap_resamples <= 1000000)) {
    throw core::InputError("", "phase.bootstrap_resamples",
                           std::to_string(options.bootstrap_resamples),
                           "0 (no interval) to 1000000 resamples");
  }
  std::vector<ElectrodeLags> result;
  const double reach = options.max_match_cycles * period_s;
  for (const auto& electrode : electrodes) {
    ElectrodeLags lags;
    lags.electrode = electrode;
    if (!within_fields(curvature, electrode.s_m)) {
      lags.note = "outside the curvature field's positions";
      result.push_back(lags);
      continue;
    }
    lags.max_convex_times_s =
        max_convexity_times(curvature, electrode.s_m, electrode.side, period_s, options.events);
    // Each burst's crest. Bursts of one crest less than half a cycle apart are one activation
    // (noise, or a burst split in two), of which the largest by area is kept; farther apart they
    // are two cycles that the wrapped lag puts on one crest (lags near ±0.5), and both stay.
    std::vector<std::pair<double, const core::Burst*>> matched;  // (crest, burst), onset order
    for (const auto& burst : bursts) {
      if (burst.channel != electrode.channel) continue;
      if (options.skip_open_onsets && burst.open_onset) continue;
      const auto peak = nearest(lags.max_convex_times_s, burst.onset_s);
      if (!peak || std::abs(*peak - burst.onset_s) > reach) continue;
      matched.emplace_back(*peak, &burst);
    }
    std::stable_sort(matched.begin(), matched.end(), [](const auto& l, const auto& r) {
      return l.first != r.first ? l.first < r.first : l.second->onset_s < r.second->onset_s;
    });
    std::vector<std::pair<double, const core::Burst*>> by_crest;
    for (std::size_t k = 0; k < matched.size(); ++k) {
      const auto& [crest, burst] = matched[k];
      const bool same_activation = k > 0 && matched[k - 1].first == crest &&
                                   burst->onset_s - matched[k - 1].second->onset_s < 0.5 * period_s;
      if (!same_activation) {
        by_crest.emplace_back(crest, burst);
        continue;
      }
      ++lags.bursts_sharing_a_crest;
      if (burst->area > by_crest.back().second->area) by_crest.back().second = burst;
    }
    for (const auto& [crest, kept] : by_crest) {
      const core::Burst& burst = *kept;
      CycleLag lag;
      lag.onset_s = burst.onset_s;
      lag.t_max_convex_s = crest;
      lag.lag_cycles = core::phase_lag_cycles(burst.onset_s, crest, period_s);
      if (!burst.open) {
        lag.offset_s = burst.offset_s;
        lag.offset_lag_cycles = core::phase_lag_cycles(burst.offset_s, crest, period_s);
      }
      lags.cycles.push_back(lag);
    }
    if (lags.cycles.empty()) {
      lags.note = lags.max_convex_times_s.empty() ? "no convexity maximum inside the record"
                                                  : "no burst matched to a convexity maximum";
    }
    summarize(lags, options);
    result.push_back(lags);
  }
  number_crests(result, cycles, period_s,
                curvature.times_s.empty() ? 0.0 : curvature.times_s.front());
  return result;
}

std::vector<ElectrodeLags> predict_phase_lags(const core::Field& torque,
                                              const core::Field& curvature, double period_s,
                                              const std::vector<Electrode>& electrodes,
                                              const PhaseLagOptions& options) {
  const bool torque_periodic = is_one_period(torque.times_s, period_s);
  const bool curvature_periodic = is_one_period(curvature.times_s, period_s);
  std::vector<ElectrodeLags> result;
  for (const auto& electrode : electrodes) {
    ElectrodeLags lags;
    lags.electrode = electrode;
    if (!within_fields(torque, electrode.s_m) || !within_fields(curvature, electrode.s_m)) {
      lags.note = "outside the model's positions";
      result.push_back(lags);
      continue;
    }
    lags.max_convex_times_s = max_convexity_times(curvature, electrode.s_m, electrode.side,
                                                  period_s, options.events, curvature_periodic);
    const auto onsets =
        torque_onset_times(torque, electrode.s_m, electrode.side, period_s, torque_periodic);
    for (double onset : onsets) {
      // A periodic model's events repeat every T: compare against the convexity maxima of the
      // neighbouring periods too.
      std::vector<double> candidates;
      for (double t : lags.max_convex_times_s) {
        if (curvature_periodic) {
          for (int k = -1; k <= 1; ++k) candidates.push_back(t + k * period_s);
        } else {
          candidates.push_back(t);
        }
      }
      std::sort(candidates.begin(), candidates.end());
      const auto peak = nearest(candidates, onset);
      if (!peak || std::abs(*peak - onset) > options.max_match_cycles * period_s) continue;
      CycleLag lag;
      lag.onset_s = onset;
      lag.t_max_convex_s = *peak;
      lag.lag_cycles = core::phase_lag_cycles(onset, *peak, period_s);
      lags.cycles.push_back(lag);
    }
    if (lags.cycles.empty()) lags.note = "the torque never switches to shortening this side";
    summarize(lags, options);
    result.push_back(lags);
  }
  return result;
}

core::Field model_curvature_field(const core::BodyWave& wave, const std::vector<double>& times_s,
                                  const std::vector<double>& positions_s_m) {
  core::Field field;
  field.name = "curvature";
  field.units = "1/m";
  field.sign_convention = core::kCurvatureSign;
  field.times_s = times_s;
  field.positions_s_m = positions_s_m;
  field.values.resize(Eigen::Index(times_s.size()), Eigen::Index(positions_s_m.size()));
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    for (std::size_t j = 0; j < positions_s_m.size(); ++j) {
      field.values(Eigen::Index(i), Eigen::Index(j)) = wave.curvature(positions_s_m[j], times_s[i]);
    }
  }
  return field;
}

core::PhaseLagTable comparison_table(const std::vector<ElectrodeLags>& measured,
                                     const std::vector<ElectrodeLags>* rft,
                                     const std::vector<ElectrodeLags>* dem) {
  auto find = [](const std::vector<ElectrodeLags>* model, int channel) -> std::optional<double> {
    if (!model) return std::nullopt;
    for (const auto& lags : *model) {
      if (lags.electrode.channel == channel && lags.onset_lag.n > 0) return lags.onset_lag.mean;
    }
    return std::nullopt;
  };
  core::PhaseLagTable table;
  for (const auto& lags : measured) {
    core::PhaseLagRow row;
    row.s_m = lags.electrode.s_m;
    row.s_svl = lags.electrode.s_svl;
    row.side = lags.electrode.side;
    row.n_cycles = lags.onset_lag.n;
    row.measured_mean = lags.onset_lag.mean;
    row.measured_sd = lags.onset_lag.sd;
    row.predicted_rft = find(rft, lags.electrode.channel);
    row.predicted_dem = find(dem, lags.electrode.channel);
    table.push_back(row);
  }
  return table;
}

std::optional<double> residual_rft(const core::PhaseLagRow& row) {
  if (!row.predicted_rft || !std::isfinite(row.measured_mean)) return std::nullopt;
  return core::wrap_phase(row.measured_mean - *row.predicted_rft);
}

std::optional<double> residual_dem(const core::PhaseLagRow& row) {
  if (!row.predicted_dem || !std::isfinite(row.measured_mean)) return std::nullopt;
  return core::wrap_phase(row.measured_mean - *row.predicted_dem);
}

}  // namespace scincus::neuromech
