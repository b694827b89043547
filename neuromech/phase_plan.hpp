#pragma once
// Bursts placed at a prescribed phase lag after the maximal convexity of their side: the ground
// truth of synthetic trials (sample_data/, end-to-end tests), built with the same event finder and
// lag definition the measurement uses, so the truth is stated in the measurement's own terms.
#include <vector>

#include "core/field.hpp"
#include "neuromech/phase_lags.hpp"

namespace scincus::neuromech {

struct PlannedBurst {
  int channel = 0;
  double onset_s = 0.0;
  double offset_s = 0.0;
  double max_convex_s = 0.0;
  double lag_cycles = 0.0;
};

// For each electrode e and each maximal convexity t_c of its side at its position in `curvature`
// (a densely sampled, noise-free field), a burst from t_c + lag[e]·T lasting duty·T, kept when it
// lies inside [t_begin, t_end].
std::vector<PlannedBurst> plan_phase_locked_bursts(const core::Field& curvature, double period_s,
                                                   const std::vector<Electrode>& electrodes,
                                                   const std::vector<double>& lag_cycles,
                                                   double duty, double t_begin_s, double t_end_s);

// Speed of the activation wave when the lag changes along the body by lag_slope cycles per metre
// over a curvature wave of speed v_curvature: t_onset(s) = t_c(s) + lag(s) T, so
// 1/v_EMG = 1/v_curvature + lag_slope · T.
double activation_wave_speed(double v_curvature_m_s, double lag_slope_cycles_per_m,
                             double period_s);

}  // namespace scincus::neuromech
