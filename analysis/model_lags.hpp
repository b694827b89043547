#pragma once
// Predicted phase lags from a model's torque field, for RFT and DEM alike: the model body's own
// curvature (core::BodyWave for the wave it was driven with) gives each position's time of maximal
// convexity, and neuromech predicts the onset from the torque there. Electrodes sit on the model
// body at the same fraction of body length as on the animal; results are reported on the animal.
#include <limits>
#include <vector>

#include "core/body_wave.hpp"
#include "core/field.hpp"
#include "core/side.hpp"
#include "neuromech/phase_lags.hpp"

namespace scincus::analysis {

// Where the predictions are wanted, on the animal.
struct ModelLagInput {
  double animal_length_m = 0.0;
  double svl_m = 0.0;
  std::vector<neuromech::Electrode> electrodes;  // on the animal
  std::vector<double> curve_positions_model_m;   // where the figure's curve is predicted (model s)
  core::Side curve_side = core::Side::left;
  neuromech::PhaseLagOptions phase;
};

struct ModelLags {
  std::vector<neuromech::ElectrodeLags> at_electrodes;  // positions on the model body
  std::vector<neuromech::ElectrodeLags> along_body;     // positions on the animal (SVL, m)
};

// The rows of a field with t0 <= t < t1 (t1 = ∞: to the end of the record).
core::Field time_window(const core::Field& field, double t0,
                        double t1 = std::numeric_limits<double>::infinity());

// The periodic part of a model's field at frequency f: at each position, the least-squares fit of
// a0 + Σ_{k=1..harmonics} (a_k cos 2πkft + b_k sin 2πkft) over the record, evaluated at the
// record's times. A DEM torque jumps from sample to sample as grain contacts make and break; its
// sign changes between the true onsets would each read as an onset, so the DEM prediction uses
// this cycle average instead. InputError when the record is shorter than one cycle.
core::Field periodic_part(const core::Field& field, double f_hz, int harmonics = 3);

// torque: τ(s,t) on the model body's arc length; model: that body and the wave that drove it.
ModelLags predict_lags_from_model(const core::Field& torque, const core::BodyWave& model,
                                  const ModelLagInput& input);

// How far a noisy model's predicted lags are from settled: the record cut into whole cycles from
// its first time (a last part short of a cycle left out), each cycle's own periodic part giving its
// own lags, and at each electrode and curve position SE = circular SD over the cycles / √(cycles)
// (NaN where fewer than two cycles give a lag). Index-aligned with ModelLags::at_electrodes and
// along_body.
struct ModelLagSpread {
  int cycles = 0;
  std::vector<double> at_electrodes_se, along_body_se;  // cycles
  double largest_along_body() const;                    // NaN when none is finite
};
ModelLagSpread cycle_spread(const core::Field& torque, const core::BodyWave& model,
                            const ModelLagInput& input, int harmonics = 3);

}  // namespace scincus::analysis
