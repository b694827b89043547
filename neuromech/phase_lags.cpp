#include "neuromech/phase_lags.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

void summarize(ElectrodeLags& lags) {
  std::vector<double> onsets, offsets;
  for (const auto& cycle : lags.cycles) {
    onsets.push_back(cycle.lag_cycles);
    if (cycle.offset_lag_cycles) offsets.push_back(*cycle.offset_lag_cycles);
  }
  lags.onset_lag = circular_stats(onsets);
  lags.offset_lag = circular_stats(offsets);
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

CircularStats circular_stats(const std::vector<double>& cycles) {
  CircularStats stats;
  stats.n = int(cycles.size());
  if (cycles.empty()) return stats;
  double c = 0.0, s = 0.0;
  for (double x : cycles) {
    c += std::cos(core::kTwoPi * x);
    s += std::sin(core::kTwoPi * x);
  }
  stats.mean = core::wrap_phase(std::atan2(s, c) / core::kTwoPi);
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
    for (const auto& burst : bursts) {
      if (burst.channel != electrode.channel) continue;
      if (options.skip_open_onsets && burst.open_onset) continue;
      const auto peak = nearest(lags.max_convex_times_s, burst.onset_s);
      if (!peak || std::abs(*peak - burst.onset_s) > reach) continue;
      CycleLag lag;
      lag.cycle = cycle_at(cycles, burst.onset_s);
      lag.onset_s = burst.onset_s;
      lag.t_max_convex_s = *peak;
      lag.lag_cycles = core::phase_lag_cycles(burst.onset_s, *peak, period_s);
      if (!burst.open) {
        lag.offset_s = burst.offset_s;
        lag.offset_lag_cycles = core::phase_lag_cycles(burst.offset_s, *peak, period_s);
      }
      lags.cycles.push_back(lag);
    }
    if (lags.cycles.empty()) {
      lags.note = lags.max_convex_times_s.empty() ? "no convexity maximum inside the record"
                                                  : "no burst matched to a convexity maximum";
    }
    summarize(lags);
    result.push_back(lags);
  }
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
    summarize(lags);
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
