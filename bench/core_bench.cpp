// Cost of evaluating the inextensible travelling-wave body, which every model samples per element
// and phase. Run: build/bench/bench_core
#include <benchmark/benchmark.h>

#include "core/body_wave.hpp"

namespace {

void BM_BodyWaveConstruct(benchmark::State& state) {
  const double a_over_lambda = double(state.range(0)) / 100.0;
  for (auto _ : state) {
    scincus::core::BodyWave wave(0.1, a_over_lambda, 1.0, 2.0);
    benchmark::DoNotOptimize(wave.lambda_m());
  }
}
BENCHMARK(BM_BodyWaveConstruct)->Arg(2)->Arg(20)->Arg(100);

void BM_BodyWaveCurvature(benchmark::State& state) {
  scincus::core::BodyWave wave(0.1, 0.2, 1.0, 2.0);
  double s = 0.0;
  for (auto _ : state) {
    s += 1e-4;
    if (s > 0.1) s = 0.0;
    benchmark::DoNotOptimize(wave.curvature(s, 0.013));
  }
}
BENCHMARK(BM_BodyWaveCurvature);

}  // namespace

BENCHMARK_MAIN();
