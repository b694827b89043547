#include "neuromech/cycles.hpp"

#include <cmath>

#include "core/error.hpp"

namespace scincus::neuromech {

std::vector<Cycle> cut_cycles(double t_begin_s, double t_end_s, double period_s,
                              double t_origin_s) {
  std::vector<Cycle> cycles;
  if (!(period_s > 0.0) || !(t_end_s >= t_begin_s)) return cycles;
  const int first = int(std::floor((t_begin_s - t_origin_s) / period_s));
  for (int k = first;; ++k) {
    const double start = t_origin_s + k * period_s;
    if (start > t_end_s) break;
    const double end = start + period_s;
    if (end <= t_begin_s) continue;
    cycles.push_back({k, start, end});
  }
  return cycles;
}

double period_from_wave(const core::WaveParameters& wave) {
  const double f = wave.f_hz.value;
  if (!std::isfinite(f) || f <= 0.0) {
    throw core::InputError("", "/kinematics@f_hz", core::format_value(f),
                           "a positive undulation frequency (run `scincus wave` first)");
  }
  return 1.0 / f;
}

std::vector<Cycle> cut_cycles(const core::WaveParameters& wave, const core::Field& curvature) {
  const double period = period_from_wave(wave);
  if (curvature.times_s.empty()) return {};
  const double t0 = curvature.times_s.front();
  return cut_cycles(t0, curvature.times_s.back(), period, t0);
}

std::optional<int> cycle_at(const std::vector<Cycle>& cycles, double t_s) {
  for (const auto& cycle : cycles) {
    if (t_s >= cycle.start_s && t_s < cycle.end_s) return cycle.index;
  }
  return std::nullopt;
}

void assign_cycles(core::BurstTable& bursts, const std::vector<Cycle>& cycles) {
  for (auto& burst : bursts) burst.cycle = cycle_at(cycles, burst.onset_s);
}

}  // namespace scincus::neuromech
