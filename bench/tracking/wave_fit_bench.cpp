// Wave fit: cost per fit (10 markers × 500 frames, FFT guesses included), coverage of the standard
// errors over 50 seeded trials, and fit error / ms per fit versus solver tolerance.
// Ground truth: tests/tracking/synthetic_wave.hpp (core::BodyWave + Gaussian noise).
// Run: build/bench/tracking/bench_tracking_wave_fit [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tests/tracking/synthetic_wave.hpp"
#include "tracking/wave_fit.hpp"

namespace {

using scincus::testing::make_tracks;
using scincus::testing::SyntheticWave;
using scincus::testing::truth_of;
namespace tracking = scincus::tracking;

SyntheticWave issue_trial(unsigned seed) {
  SyntheticWave spec;  // 2 s at 250 fps, 10 markers, 0.05 mm noise (≈ 0.5 px at 10 px/mm)
  spec.seed = seed;
  return spec;
}

// Arg 0: standard errors off, 1: on ((JᵀJ)⁻¹ of the projected Jacobian, tracking/wave_fit.cpp).
void BM_WaveFit(benchmark::State& state) {
  const auto tracks = make_tracks(issue_trial(1));
  tracking::WaveFitOptions options;
  options.standard_errors = state.range(0) != 0;
  options.per_frame_offset = state.range(1) != 0;
  double guess = 0, solve = 0, covariance = 0;
  for (auto _ : state) {
    const auto fit = tracking::fit_wave(tracks, options);
    benchmark::DoNotOptimize(fit.wave.f_hz.value);
    guess += fit.guess_s;
    solve += fit.solve_s;
    covariance += fit.covariance_s;
  }
  const double n = double(state.iterations());
  state.counters["guess_ms"] = guess / n * 1e3;
  state.counters["solve_ms"] = solve / n * 1e3;
  state.counters["covariance_ms"] = covariance / n * 1e3;
}
BENCHMARK(BM_WaveFit)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"se", "offset"})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// Fraction of 50 seeded trials whose 95 % interval (value ± 1.96 se) holds the truth.
void BM_WaveFitCoverage(benchmark::State& state) {
  for (auto _ : state) {
    int covered[5] = {0, 0, 0, 0, 0};
    double worst[4] = {0, 0, 0, 0};
    const int trials = 50;
    for (int seed = 1; seed <= trials; ++seed) {
      const auto spec = issue_trial(unsigned(seed) + 1000u);
      const auto truth = truth_of(spec);
      const auto fit = tracking::fit_wave(make_tracks(spec));
      const auto& w = fit.wave;
      const scincus::core::Estimate* e[5] = {&w.amplitude_m, &w.lambda_m, &w.f_hz, &w.eta,
                                             &w.v_x_m_s};
      const double t[5] = {truth.amplitude_m, truth.lambda_m, truth.f_hz, truth.eta, truth.v_x_m_s};
      for (int i = 0; i < 5; ++i) covered[i] += std::abs(e[i]->value - t[i]) <= 1.96 * e[i]->se;
      for (int i = 0; i < 3; ++i)
        worst[i] = std::max(worst[i], std::abs(e[i]->value / t[i] - 1.0) * 100.0);
      worst[3] = std::max(worst[3], std::abs(w.eta.value - truth.eta));
    }
    state.counters["cover_A"] = double(covered[0]) / trials;
    state.counters["cover_lambda"] = double(covered[1]) / trials;
    state.counters["cover_f"] = double(covered[2]) / trials;
    state.counters["cover_eta"] = double(covered[3]) / trials;
    state.counters["cover_v_x"] = double(covered[4]) / trials;
    state.counters["max_err_A_pct"] = worst[0];
    state.counters["max_err_lambda_pct"] = worst[1];
    state.counters["max_err_f_pct"] = worst[2];
    state.counters["max_err_eta"] = worst[3];
  }
}
BENCHMARK(BM_WaveFitCoverage)->Iterations(1)->Unit(benchmark::kMillisecond);

// Arg: −log10 of the solver's function and parameter tolerance. Counters: worst relative error
// of A, λ, f over 10 seeds (percent) and Ceres iterations per fit; one benchmark iteration is
// 10 fits, so ms per fit is the CPU column / 10.
void BM_WaveFitTolerance(benchmark::State& state) {
  tracking::WaveFitOptions options;
  options.function_tolerance = std::pow(10.0, -double(state.range(0)));
  options.parameter_tolerance = options.function_tolerance;
  options.standard_errors = false;
  std::vector<scincus::core::MarkerTracks> trials;
  std::vector<scincus::testing::SyntheticTruth> truths;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    trials.push_back(make_tracks(issue_trial(seed + 2000u)));
    truths.push_back(truth_of(issue_trial(seed + 2000u)));
  }
  double worst = 0.0;
  int iterations = 0, fits = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      const auto fit = tracking::fit_wave(trials[i], options);
      const auto& w = fit.wave;
      worst = std::max({worst, std::abs(w.amplitude_m.value / truths[i].amplitude_m - 1.0),
                        std::abs(w.lambda_m.value / truths[i].lambda_m - 1.0),
                        std::abs(w.f_hz.value / truths[i].f_hz - 1.0)});
      iterations += fit.iterations;
      ++fits;
    }
  }
  state.counters["max_err_pct"] = worst * 100.0;
  state.counters["ceres_iterations"] = double(iterations) / fits;
  state.counters["ms_per_fit"] = benchmark::Counter(
      double(fits) * 1e-3, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WaveFitTolerance)
    ->DenseRange(2, 12, 2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
