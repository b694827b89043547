#pragma once
// The DEM step of `scincus analyze`: the configured swimmer scene, driven with the trial's fitted
// wave (A/λ, ξ, f), gives the joint-torque field τ(s,t) from which neuromech predicts the onset
// at each electrode, as it does from the RFT torque, after averaging it over the simulated cycles
// (analysis::periodic_part). The scene is a file or a shipped scene (dem/shipped_scenes.hpp; the
// default, sandfish_reduced); its bed is a given bed file, the scene's own, or prepared once and
// kept in a cache folder (dem/bed_cache.hpp). The scene keeps its own body and medium;
// electrodes are placed on the model body at the same fraction of body length as on the animal.
// Wiring only: the simulation is dem/, the phase lags neuromech/.
#include <filesystem>
#include <string>
#include <vector>

#include "analysis/model_lags.hpp"
#include "core/field.hpp"
#include "core/side.hpp"
#include "core/termination.hpp"
#include "neuromech/phase_lags.hpp"

namespace scincus::analysis {

struct DemPredictionInput {
  std::string scene;  // a scene TOML with a [swimmer], or a shipped scene's name ("": the default)
  std::filesystem::path bed;        // a prepared bed for the scene; empty: the scene's or cached
  std::filesystem::path bed_cache;  // where prepared beds are kept; empty: not kept
  int threads = 0;                  // 0: all cores (the result does not depend on it)
  double a_over_lambda = 0.0, xi = 1.0, f_hz = 0.0;
  double body_length_m = 0.0;  // the animal's L (electrode s_m → fraction of the body)
  double svl_m = 0.0;
  double cycles = 2.0;  // simulated after the swimmer's amplitude ramp
  std::vector<neuromech::Electrode> electrodes;
  int curve_positions = 25;
  core::Side curve_side = core::Side::left;
  neuromech::PhaseLagOptions phase;
};

struct DemPrediction {
  std::string scene;
  // Where the grains came from: "bed file", "scene bed file", "cache" (reused), "prepared, cached"
  // or "prepared" (not cached: bed_note says why, when a cache folder was given).
  std::string bed_source;
  std::filesystem::path bed_file;  // the file read or written, if any
  std::string bed_note;
  core::Termination termination = core::Termination::converged;  // the run's (dem::RunResult)
  std::string message;
  double eta = 0.0, v_x_m_s = 0.0;
  double model_length_m = 0.0;
  int particles = 0;
  core::Field torque;  // after the ramp, on the model body's arc length
  std::vector<neuromech::ElectrodeLags> at_electrodes;
  std::vector<neuromech::ElectrodeLags> along_body;  // for the figure's curve (SVL of the animal)
  // The lags' standard errors from the simulated cycles one by one (analysis::cycle_spread).
  ModelLagSpread spread;
};

// The shipped scene used when [analysis] dem_scene is empty.
inline constexpr const char* kDefaultDemScene = "sandfish_reduced";

// Where analyze keeps prepared beds: $SCINCUS_CACHE_DIR/beds, else $XDG_CACHE_HOME/scincus/beds,
// else $HOME/.cache/scincus/beds; empty when none of them is set.
std::filesystem::path default_bed_cache_dir();

DemPrediction predict_with_dem(const DemPredictionInput& input);

}  // namespace scincus::analysis
