#pragma once
// Locomotor cycles cut from the fitted kinematics: one per period T = 1/f, counted from the start
// of the kinematic record, and the assignment of EMG bursts to them.
#include <optional>
#include <vector>

#include "core/burst.hpp"
#include "core/field.hpp"
#include "core/wave.hpp"

namespace scincus::neuromech {

struct Cycle {
  int index = 0;
  double start_s = 0.0;  // trial clock
  double end_s = 0.0;    // start_s + T
};

// Cycles [t_origin + kT, t_origin + (k+1)T) that overlap [t_begin, t_end]. The first and last may
// be partial; they are still listed so every burst in the record gets a cycle number.
std::vector<Cycle> cut_cycles(double t_begin_s, double t_end_s, double period_s, double t_origin_s);
// The same over the time span of a kinematic field (curvature), with T from the fitted f.
// InputError when f is missing or not positive.
std::vector<Cycle> cut_cycles(const core::WaveParameters& wave, const core::Field& curvature);

// Index of the cycle containing t, or nullopt outside every cycle.
std::optional<int> cycle_at(const std::vector<Cycle>& cycles, double t_s);

// Sets Burst::cycle from the onset time (bursts outside the kinematic record keep no cycle).
void assign_cycles(core::BurstTable& bursts, const std::vector<Cycle>& cycles);

// Period T = 1/f from fitted kinematics; InputError naming /kinematics@f_hz when it is unusable.
double period_from_wave(const core::WaveParameters& wave);

}  // namespace scincus::neuromech
