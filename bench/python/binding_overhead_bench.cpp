// The C++ side of the Python binding overhead (bench/python/binding_overhead.py runs this and the
// same calls through `scincus`): tracking::fit_wave and emg::analyze_emg on a trial file's tracks
// and EMG, default settings. The trial is named by SCINCUS_BENCH_TRIAL (the sample trial).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/trial_file.hpp"
#include "emg/bursts.hpp"
#include "tracking/wave_fit.hpp"

namespace {

std::string trial_path() {
  const char* path = std::getenv("SCINCUS_BENCH_TRIAL");
  return path ? path : "";
}

void BM_FitWave(benchmark::State& state) {
  const auto file = scincus::core::open_trial(trial_path());
  const auto tracks = scincus::core::read_tracks(file);
  for (auto _ : state) {
    benchmark::DoNotOptimize(scincus::tracking::fit_wave(tracks));
  }
}
BENCHMARK(BM_FitWave)->Unit(benchmark::kMillisecond);

// The same with the caches cleared before each call (8 MB written, untimed), as the interpreter's
// own work between Python calls may leave them: whether a Python-side excess is the binding or the
// surroundings of the call.
void BM_FitWaveColdCache(benchmark::State& state) {
  const auto file = scincus::core::open_trial(trial_path());
  const auto tracks = scincus::core::read_tracks(file);
  std::vector<char> other(std::size_t(8) << 20);
  char value = 1;
  for (auto _ : state) {
    state.PauseTiming();
    std::fill(other.begin(), other.end(), value++);
    benchmark::DoNotOptimize(other.data());
    state.ResumeTiming();
    benchmark::DoNotOptimize(scincus::tracking::fit_wave(tracks));
  }
}
BENCHMARK(BM_FitWaveColdCache)->Unit(benchmark::kMillisecond);

void BM_EmgBursts(benchmark::State& state) {
  const auto file = scincus::core::open_trial(trial_path());
  const auto recording = scincus::core::read_emg(file);
  const scincus::emg::BurstOptions options;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scincus::emg::analyze_emg(recording, options));
  }
}
BENCHMARK(BM_EmgBursts)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
