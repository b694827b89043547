#include "analysis/dem_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "analysis/model_lags.hpp"
#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "dem/bed_cache.hpp"
#include "dem/scene.hpp"
#include "dem/shipped_scenes.hpp"
#include "dem/simulation.hpp"

namespace scincus::analysis {
namespace {

// A bed the scene does not name: prepared (with no body in the box, as dem::bed_scene), and kept
// in input.bed_cache when one is given.
dem::Particles generated_bed(const dem::Scene& scene, const DemPredictionInput& input,
                             DemPrediction& out) {
  dem::CachedBed cached = dem::cached_bed(scene, input.bed_cache, input.threads);
  out.bed_source = cached.reused ? "cache" : cached.file.empty() ? "prepared" : "prepared, cached";
  out.bed_file = cached.file;
  out.bed_note = cached.note;
  return std::move(cached.grains);
}

}  // namespace

std::filesystem::path default_bed_cache_dir() {
  if (const char* dir = std::getenv("SCINCUS_CACHE_DIR"); dir && *dir) {
    return std::filesystem::path(dir) / "beds";
  }
  if (const char* dir = std::getenv("XDG_CACHE_HOME"); dir && *dir) {
    return std::filesystem::path(dir) / "scincus" / "beds";
  }
  if (const char* home = std::getenv("HOME"); home && *home) {
    return std::filesystem::path(home) / ".cache" / "scincus" / "beds";
  }
  return {};
}

DemPrediction predict_with_dem(const DemPredictionInput& input) {
  dem::Scene scene =
      dem::load_scene_or_shipped(input.scene.empty() ? kDefaultDemScene : input.scene);
  const std::string scene_name = scene.file.string();
  if (!scene.swimmer) {
    throw core::InputError(scene_name, "[swimmer]", "missing",
                           "a swimmer scene for analysis.dem (e.g. sandfish_reduced)");
  }
  auto& swimmer = *scene.swimmer;
  swimmer.a_over_lambda = input.a_over_lambda;
  swimmer.xi = input.xi;
  swimmer.f_hz = input.f_hz;
  swimmer.beta0_rad = 0.0;  // the robot form's amplitude follows A/λ
  const double ramp_s = swimmer.ramp_cycles / input.f_hz;
  // Half a cycle after the ramp lets the grains' response settle before the torque is used.
  const double settle_s = ramp_s + 0.5 / input.f_hz;
  scene.run.duration_s = std::max(scene.run.duration_s, settle_s + input.cycles / input.f_hz);
  dem::validate_scene(scene);
  dem::RunOptions options;
  options.threads = input.threads;
  options.bed = input.bed;
  DemPrediction out;
  out.scene = scene_name;
  dem::RunResult run;
  if (!input.bed.empty() || scene.bed.source == dem::BedSource::file) {
    out.bed_source = input.bed.empty() ? "scene bed file" : "bed file";
    out.bed_file = input.bed.empty() ? std::filesystem::path(scene.bed.file) : input.bed;
    run = dem::run_scene(scene, options);
  } else {
    run = dem::run_scene_on(scene, generated_bed(scene, input, out), options);
  }
  if (!run.swimmer || run.swimmer->torque.time_count() == 0) {
    throw core::SolveError(scene_name, "swimmer torque", "not recorded",
                           "[recorders] joint_torques = true");
  }
  out.termination = run.termination;
  out.message = run.message;
  out.eta = run.swimmer->eta;
  out.v_x_m_s = run.swimmer->v_x_m_s;
  out.model_length_m = swimmer.length_m;
  out.particles = run.particles;
  out.torque = time_window(run.swimmer->torque, settle_s);
  const core::BodyWave model(swimmer.length_m, input.a_over_lambda, input.xi, input.f_hz);
  ModelLagInput where;
  where.animal_length_m = input.body_length_m;
  where.svl_m = input.svl_m;
  where.electrodes = input.electrodes;
  // The curve runs between the first and last joint (torque vanishes at the free ends).
  const double s0 = out.torque.positions_s_m.front(), s1 = out.torque.positions_s_m.back();
  const int n = std::max(2, input.curve_positions);
  for (int k = 0; k < n; ++k) where.curve_positions_model_m.push_back(s0 + (s1 - s0) * k / (n - 1));
  where.curve_side = input.curve_side;
  where.phase = input.phase;
  // Onsets from the cycle-averaged torque: the raw DEM torque's sign flickers with the contacts.
  auto lags = predict_lags_from_model(periodic_part(out.torque, input.f_hz), model, where);
  out.at_electrodes = std::move(lags.at_electrodes);
  out.along_body = std::move(lags.along_body);
  out.spread = cycle_spread(out.torque, model, where);
  return out;
}

}  // namespace scincus::analysis
