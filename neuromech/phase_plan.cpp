#include "neuromech/phase_plan.hpp"

#include "core/error.hpp"

namespace scincus::neuromech {

std::vector<PlannedBurst> plan_phase_locked_bursts(const core::Field& curvature, double period_s,
                                                   const std::vector<Electrode>& electrodes,
                                                   const std::vector<double>& lag_cycles,
                                                   double duty, double t_begin_s, double t_end_s) {
  if (lag_cycles.size() != electrodes.size()) {
    throw core::InputError("", "lags", std::to_string(lag_cycles.size()),
                           "one lag per electrode (" + std::to_string(electrodes.size()) + ")");
  }
  std::vector<PlannedBurst> bursts;
  for (std::size_t e = 0; e < electrodes.size(); ++e) {
    const auto& electrode = electrodes[e];
    for (double t : max_convexity_times(curvature, electrode.s_m, electrode.side, period_s)) {
      PlannedBurst burst;
      burst.channel = electrode.channel;
      burst.max_convex_s = t;
      burst.lag_cycles = lag_cycles[e];
      burst.onset_s = t + lag_cycles[e] * period_s;
      burst.offset_s = burst.onset_s + duty * period_s;
      if (burst.onset_s >= t_begin_s && burst.offset_s <= t_end_s) bursts.push_back(burst);
    }
  }
  return bursts;
}

double activation_wave_speed(double v_curvature_m_s, double lag_slope_cycles_per_m,
                             double period_s) {
  return 1.0 / (1.0 / v_curvature_m_s + lag_slope_cycles_per_m * period_s);
}

}  // namespace scincus::neuromech
