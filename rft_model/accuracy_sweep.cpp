#include "rft_model/accuracy_sweep.hpp"

#include <cmath>

#include <fmt/format.h>

#include "rft_model/self_propulsion.hpp"

namespace scincus::rft {
namespace {

// CPU seconds per solve, repeated until the measurement spans at least min_seconds.
double seconds_per_solve(const Medium& medium, const Body& body, const WaveSpec& wave,
                         const PropulsionOptions& options, double min_seconds, Propulsion& result) {
  const double start = core::thread_cpu_seconds();
  int repeats = 0;
  double elapsed = 0.0;
  do {
    result = solve_propulsion(medium, body, wave, options);
    ++repeats;
    elapsed = core::thread_cpu_seconds() - start;
  } while (elapsed < min_seconds);
  return elapsed / repeats;
}

}  // namespace

core::AccuracySweep quadrature_accuracy_sweep(bool quick) {
  const Medium medium = placeholder_medium();
  const Body body;  // default: uniform, 30 % head drag
  WaveSpec wave;
  wave.a_over_lambda = 0.22;
  PropulsionOptions base;
  base.recoil = true;

  PropulsionOptions fine = base;
  fine.elements = quick ? 256 : 1024;
  fine.phases = quick ? 256 : 1024;
  const Propulsion reference = solve_propulsion(medium, body, wave, fine);

  core::AccuracySweep sweep;
  sweep.module = "rft_model";
  sweep.title = "self-propulsion quadrature (recoil on, A/λ = 0.22, placeholder medium)";
  sweep.error_label = "|η − η_ref|";
  sweep.cost_label = "CPU ms per solve";
  sweep.reference =
      fmt::format("the same solve with {} elements × {} Gauss points × {} phases (η_ref = {:.8f})",
                  fine.elements, fine.gauss_points, fine.phases, reference.eta);
  sweep.details = "rft_model.md";
  const PropulsionOptions defaults;
  const std::vector<int> sizes =
      quick ? std::vector<int>{8, 16, 32, 64} : std::vector<int>{8, 16, 32, 64, 128};
  for (int gauss : {1, 2}) {
    for (int elements : sizes) {
      PropulsionOptions options = base;
      options.elements = elements;
      options.gauss_points = gauss;
      options.phases = elements * gauss;  // as many phases as nodes: both errors shrink together
      Propulsion result;
      const double seconds =
          seconds_per_solve(medium, body, wave, options, quick ? 0.02 : 0.2, result);
      core::AccuracyPoint point;
      point.setting = fmt::format("{} × {} nodes, {} phases", elements, gauss, options.phases);
      point.error = std::abs(result.eta - reference.eta);
      point.cost = 1e3 * seconds;
      point.is_default = elements == defaults.elements && gauss == defaults.gauss_points &&
                         options.phases == defaults.phases;
      sweep.points.push_back(point);
    }
  }
  return sweep;
}

}  // namespace scincus::rft
