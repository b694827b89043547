#include "apps/dem_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "dem/scene.hpp"
#include "dem/simulation.hpp"

namespace scincus::apps {
namespace {

// The rows of a field at or after t0.
core::Field from_time(const core::Field& field, double t0) {
  core::Field out = field;
  const auto first = std::lower_bound(field.times_s.begin(), field.times_s.end(), t0);
  const auto skip = int(first - field.times_s.begin());
  out.times_s.assign(first, field.times_s.end());
  out.values = field.values.bottomRows(field.time_count() - skip);
  return out;
}

// The electrodes moved onto the model body: same fraction of body length.
std::vector<neuromech::Electrode> on_model(std::vector<neuromech::Electrode> electrodes,
                                           double animal_length_m, double model_length_m) {
  for (auto& e : electrodes) e.s_m *= model_length_m / animal_length_m;
  return electrodes;
}

}  // namespace

DemPrediction predict_with_dem(const DemPredictionInput& input) {
  dem::Scene scene = dem::load_scene(input.scene);
  if (!scene.swimmer) {
    throw core::InputError(input.scene.string(), "[swimmer]", "missing",
                           "a swimmer scene for analysis.dem (e.g. dem/scenes/tiny_sandfish.toml)");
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
  options.threads = 1;
  const dem::RunResult run = dem::run_scene(scene, options);
  if (!run.swimmer || run.swimmer->torque.time_count() == 0) {
    throw core::SolveError(input.scene.string(), "swimmer torque", "not recorded",
                           "[recorders] joint_torques = true");
  }
  DemPrediction out;
  out.scene = input.scene.string();
  out.eta = run.swimmer->eta;
  out.v_x_m_s = run.swimmer->v_x_m_s;
  out.model_length_m = swimmer.length_m;
  out.particles = run.particles;
  out.torque = from_time(run.swimmer->torque, settle_s);
  const core::BodyWave model(swimmer.length_m, input.a_over_lambda, input.xi, input.f_hz);
  const auto curvature =
      neuromech::model_curvature_field(model, out.torque.times_s, out.torque.positions_s_m);
  const double period = 1.0 / input.f_hz;
  out.at_electrodes = neuromech::predict_phase_lags(
      out.torque, curvature, period,
      on_model(input.electrodes, input.body_length_m, swimmer.length_m), input.phase);
  // The curve runs between the first and last joint (torque vanishes at the free ends).
  std::vector<neuromech::Electrode> along;
  const double s0 = out.torque.positions_s_m.front(), s1 = out.torque.positions_s_m.back();
  const int n = std::max(2, input.curve_positions);
  for (int j = 0; j < n; ++j) {
    const double s_model = s0 + (s1 - s0) * j / (n - 1);
    const double s_animal = s_model * input.body_length_m / swimmer.length_m;
    along.push_back({-1 - j, "", s_animal / input.svl_m, s_model, input.curve_side});
  }
  out.along_body = neuromech::predict_phase_lags(out.torque, curvature, period, along, input.phase);
  // Report positions in the animal's SVL (the figure's axis).
  for (auto& lags : out.along_body) lags.electrode.s_m *= input.body_length_m / swimmer.length_m;
  return out;
}

}  // namespace scincus::apps
