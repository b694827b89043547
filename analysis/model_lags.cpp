#include "analysis/model_lags.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/QR>

#include "core/error.hpp"
#include "core/units.hpp"

namespace scincus::analysis {

core::Field time_window(const core::Field& field, double t0, double t1) {
  core::Field out = field;
  const auto first = std::lower_bound(field.times_s.begin(), field.times_s.end(), t0);
  const auto last = std::lower_bound(first, field.times_s.end(), t1);
  out.times_s.assign(first, last);
  out.values = field.values.middleRows(int(first - field.times_s.begin()), int(last - first));
  return out;
}

core::Field periodic_part(const core::Field& field, double f_hz, int harmonics) {
  const int n = field.time_count();
  // n samples cover n sample intervals (the last sample stands for the interval after it).
  const double duration =
      n > 1 ? (field.times_s.back() - field.times_s.front()) * double(n) / double(n - 1) : 0.0;
  // One sample interval short of a cycle is a cycle: a period need not be a whole number of them.
  if (!(f_hz > 0.0) || duration * f_hz < 1.0 - 1.0 / double(std::max(n, 1))) {
    throw core::InputError("", field.name + " record",
                           core::format_value(duration * f_hz) + " cycles",
                           "at least one cycle to average over");
  }
  if (harmonics < 1 || 2 * harmonics + 1 > n) {
    throw core::InputError("", "harmonics", std::to_string(harmonics),
                           "from 1 to (samples - 1) / 2");
  }
  core::RowMatrix design(n, 2 * harmonics + 1);
  for (int i = 0; i < n; ++i) {
    const double phase = core::kTwoPi * f_hz * field.times_s[std::size_t(i)];
    design(i, 0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      design(i, 2 * k - 1) = std::cos(k * phase);
      design(i, 2 * k) = std::sin(k * phase);
    }
  }
  core::Field out = field;
  out.values = design * design.colPivHouseholderQr().solve(field.values);
  return out;
}

ModelLags predict_lags_from_model(const core::Field& torque, const core::BodyWave& model,
                                  const ModelLagInput& input) {
  const auto curvature =
      neuromech::model_curvature_field(model, torque.times_s, torque.positions_s_m);
  const double period = 1.0 / model.f_hz();
  const double model_per_animal = model.length_m() / input.animal_length_m;
  const double animal_per_model = input.animal_length_m / model.length_m();

  std::vector<neuromech::Electrode> on_model = input.electrodes;
  for (auto& e : on_model) e.s_m *= model_per_animal;
  ModelLags out;
  out.at_electrodes =
      neuromech::predict_phase_lags(torque, curvature, period, on_model, input.phase);

  // Points of the curve are not electrodes: they carry no channel (negative numbers, no name).
  std::vector<neuromech::Electrode> along;
  for (std::size_t j = 0; j < input.curve_positions_model_m.size(); ++j) {
    const double s_model = input.curve_positions_model_m[j];
    const double s_animal = s_model * animal_per_model;
    along.push_back({-1 - int(j), "", s_animal / input.svl_m, s_model, input.curve_side});
  }
  out.along_body = neuromech::predict_phase_lags(torque, curvature, period, along, input.phase);
  for (auto& lags : out.along_body) lags.electrode.s_m *= animal_per_model;
  return out;
}

double ModelLagSpread::largest_along_body() const {
  double worst = std::numeric_limits<double>::quiet_NaN();
  for (double se : along_body_se) {
    if (std::isfinite(se) && !(se <= worst)) worst = se;
  }
  return worst;
}

ModelLagSpread cycle_spread(const core::Field& torque, const core::BodyWave& model,
                            const ModelLagInput& input, int harmonics) {
  ModelLagSpread out;
  const double f_hz = model.f_hz();
  const int n = torque.time_count();
  if (n < 2 || !(f_hz > 0.0)) return out;
  const double dt = (torque.times_s.back() - torque.times_s.front()) / double(n - 1);
  std::vector<std::vector<double>> at(input.electrodes.size()),
      along(input.curve_positions_model_m.size());
  ModelLagInput one_cycle = input;
  one_cycle.phase.bootstrap_resamples = 0;
  for (int c = 0;; ++c) {
    // Windows start a rounding error early, so that a sample at a window's start is in it.
    const double t0 = torque.times_s.front() + c / f_hz - 1e-9 / f_hz;
    const core::Field window = time_window(torque, t0, t0 + 1.0 / f_hz);
    // A whole cycle as periodic_part counts one: one sample interval short of it is one.
    const int m = window.time_count();
    if (m < 2 || double(m) * dt * f_hz < 1.0 - 1.0 / double(m)) break;
    ++out.cycles;
    const auto lags =
        predict_lags_from_model(periodic_part(window, f_hz, harmonics), model, one_cycle);
    auto collect = [](const std::vector<neuromech::ElectrodeLags>& from,
                      std::vector<std::vector<double>>& into) {
      for (std::size_t k = 0; k < from.size() && k < into.size(); ++k) {
        if (from[k].onset_lag.n > 0) into[k].push_back(from[k].onset_lag.mean);
      }
    };
    collect(lags.at_electrodes, at);
    collect(lags.along_body, along);
  }
  auto standard_errors = [](const std::vector<std::vector<double>>& lags) {
    std::vector<double> se;
    for (const auto& cycles : lags) {
      const auto spread = neuromech::circular_stats(cycles);
      se.push_back(spread.n > 1 ? spread.sd / std::sqrt(double(spread.n))
                                : std::numeric_limits<double>::quiet_NaN());
    }
    return se;
  };
  out.at_electrodes_se = standard_errors(at);
  out.along_body_se = standard_errors(along);
  return out;
}

}  // namespace scincus::analysis
