#include "rft_model/sweep.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.hpp"

namespace scincus::rft {

std::string_view to_string(SweepParameter parameter) {
  switch (parameter) {
    case SweepParameter::a_over_lambda:
      return "a-over-lambda";
    case SweepParameter::xi:
      return "xi";
    case SweepParameter::head_drag:
      return "head-drag";
  }
  return "a-over-lambda";
}

bool parse(std::string_view text, SweepParameter& parameter) {
  if (text == "a-over-lambda")
    parameter = SweepParameter::a_over_lambda;
  else if (text == "xi")
    parameter = SweepParameter::xi;
  else if (text == "head-drag")
    parameter = SweepParameter::head_drag;
  else
    return false;
  return true;
}

Sweep run_sweep(const Medium& medium, const Body& body, const WaveSpec& wave,
                const PropulsionOptions& options, SweepParameter parameter, double from, double to,
                int steps) {
  if (!std::isfinite(from))
    throw core::InputError("", "from", core::format_value(from), "must be finite");
  if (!std::isfinite(to))
    throw core::InputError("", "to", core::format_value(to), "must be finite");
  if (!(to > from))
    throw core::InputError("", "to", core::format_value(to), "must be greater than --from");
  if (steps < 2 || steps > 100000) {
    throw core::InputError("", "steps", std::to_string(steps), "must be in [2, 100000]");
  }
  const auto start = std::chrono::steady_clock::now();
  Sweep sweep;
  sweep.parameter = parameter;
  for (int i = 0; i < steps; ++i) {
    const double value = from + (to - from) * i / (steps - 1);
    Body b = body;
    WaveSpec w = wave;
    switch (parameter) {
      case SweepParameter::a_over_lambda:
        w.a_over_lambda = value;
        break;
      case SweepParameter::xi:
        w.xi = value;
        break;
      case SweepParameter::head_drag:
        b.head_drag = value;
        break;
    }
    const Propulsion p = solve_propulsion(medium, b, w, options);
    SweepRow row;
    row.value = value;
    row.termination = p.termination;
    row.message = p.message;
    if (p.termination == Termination::converged) {
      row.eta = p.eta;
      row.speed_bl_per_cycle = p.speed_bl_per_cycle;
    }
    sweep.rows.push_back(row);
  }
  // Ranges without a root, reported as such (never a made-up number).
  for (std::size_t i = 0; i < sweep.rows.size(); ++i) {
    if (sweep.rows[i].termination != Termination::no_root) continue;
    std::size_t j = i;
    while (j + 1 < sweep.rows.size() && sweep.rows[j + 1].termination == Termination::no_root) ++j;
    sweep.no_root_ranges.emplace_back(sweep.rows[i].value, sweep.rows[j].value);
    i = j;
  }
  int best = -1;
  for (int i = 0; i < steps; ++i) {
    if (!sweep.rows[i].speed_bl_per_cycle) continue;
    if (best < 0 || *sweep.rows[i].speed_bl_per_cycle > *sweep.rows[best].speed_bl_per_cycle) {
      best = i;
    }
  }
  if (best < 0) {
    sweep.peak_message = "no row has a forward speed: no peak";
  } else if (best == 0 || best == steps - 1 || !sweep.rows[best - 1].speed_bl_per_cycle ||
             !sweep.rows[best + 1].speed_bl_per_cycle) {
    sweep.peak_at_edge = true;
    sweep.peak_value = sweep.rows[best].value;
    sweep.peak_speed_bl_per_cycle = sweep.rows[best].speed_bl_per_cycle;
    sweep.peak_message = fmt::format(
        "the largest speed is at the edge of the swept range (or next to a row without a root), "
        "{} = {}: widen the range to locate the peak",
        to_string(parameter), sweep.rows[best].value);
  } else {
    const double h = sweep.rows[best + 1].value - sweep.rows[best].value;
    const double y0 = *sweep.rows[best - 1].speed_bl_per_cycle;
    const double y1 = *sweep.rows[best].speed_bl_per_cycle;
    const double y2 = *sweep.rows[best + 1].speed_bl_per_cycle;
    const double curvature = y0 - 2.0 * y1 + y2;  // < 0 at an interior maximum
    const double offset = curvature < 0.0 ? 0.5 * (y0 - y2) / curvature : 0.0;
    sweep.peak_value = sweep.rows[best].value + offset * h;
    sweep.peak_speed_bl_per_cycle =
        y1 - 0.125 * (y0 - y2) * (y0 - y2) / (curvature < 0.0 ? curvature : -1e300);
    sweep.peak_message = "parabola through the largest speed and its two neighbours";
  }
  sweep.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sweep;
}

}  // namespace scincus::rft
