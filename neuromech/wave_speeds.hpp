#pragma once
// Speeds of the activation wave and of the curvature wave along the body, from regressions of
// event time on position: t(s) = t0 + s / v. Each electrode's events are brought onto one cycle by
// unwrapping its circular-mean phase along the body (adjacent electrodes are assumed less than half
// a cycle apart in phase), and every event then enters the regression, so the standard error
// reflects the cycle-to-cycle scatter.
#include <vector>

#include "core/wave.hpp"
#include "neuromech/phase_lags.hpp"

namespace scincus::neuromech {

struct TimeRegression {
  core::Estimate slope_s_per_m;  // 1 / v
  core::Estimate intercept_s;    // t at s = 0, on the cycle of the first electrode
  core::Estimate speed_m_s;      // v = 1 / slope, SE by the delta method
  int n_points = 0;
  std::vector<double> positions_s_m;            // per event
  std::vector<double> times_s;                  // per event, unwrapped
  std::vector<double> residuals_s;              // per event
  std::vector<double> electrode_positions_s_m;  // per electrode with events
  std::vector<double> electrode_mean_times_s;   // per electrode, unwrapped circular mean
};

struct WaveSpeeds {
  TimeRegression emg;        // burst onsets
  TimeRegression curvature;  // maxima of convexity at the electrodes
  core::Estimate ratio;      // v_EMG / v_curvature, SE by the delta method (independent fits)
};

// Fits a regression from (position, event times) per electrode; needs ≥ 2 distinct positions
// (SolveError otherwise, naming `what`).
TimeRegression regress_event_times(const std::vector<double>& positions_s_m,
                                   const std::vector<std::vector<double>>& event_times_s,
                                   double period_s, const char* what);

// v_EMG from the matched onsets, v_curvature from the convexity maxima of the same electrodes.
WaveSpeeds estimate_wave_speeds(const std::vector<ElectrodeLags>& lags, double period_s);

}  // namespace scincus::neuromech
