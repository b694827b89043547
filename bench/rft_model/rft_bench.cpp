// Timing of the self-propulsion solve (docs/rft_model.md, "Speed"): one solve at 64 nodes × 64
// phases with and without recoil, and a 56-point A/λ sweep.
#include <benchmark/benchmark.h>

#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"

namespace {
using namespace scincus::rft;

void BM_Solve(benchmark::State& state) {
  PropulsionOptions o;
  o.elements = int(state.range(0));
  o.gauss_points = int(state.range(1));
  o.phases = int(state.range(2));
  o.recoil = state.range(3) != 0;
  WaveSpec w;
  w.a_over_lambda = 0.22;
  const Medium m = placeholder_medium();
  const Body body;
  int evaluations = 0;
  for (auto _ : state) {
    const Propulsion p = solve_propulsion(m, body, w, o);
    evaluations = p.force_evaluations;
    benchmark::DoNotOptimize(p.eta);
  }
  state.counters["evaluations"] = evaluations;
}
BENCHMARK(BM_Solve)
    ->ArgNames({"elements", "gauss", "phases", "recoil"})
    ->Args({32, 2, 64, 1})  // the default: 64 nodes × 64 phases
    ->Args({32, 2, 64, 0})
    ->Args({64, 1, 64, 1})
    ->Args({16, 2, 32, 1})
    ->Unit(benchmark::kMicrosecond);

void BM_Sweep56(benchmark::State& state) {
  PropulsionOptions o;
  o.recoil = state.range(0) != 0;
  const Medium m = placeholder_medium();
  for (auto _ : state) {
    const Sweep s =
        run_sweep(m, Body{}, WaveSpec{}, o, SweepParameter::a_over_lambda, 0.05, 0.6, 56);
    benchmark::DoNotOptimize(s.peak_value);
  }
}
BENCHMARK(BM_Sweep56)->ArgNames({"recoil"})->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
