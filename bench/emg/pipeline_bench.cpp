// Throughput of the EMG pipeline (Google Benchmark), one thread: samples per second (channels ×
// samples) and the real-time factor (record seconds × channels processed per CPU second /
// channels).
//   bench_emg_pipeline --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <cmath>

#include "core/units.hpp"
#include "emg/bursts.hpp"
#include "emg/filters.hpp"
#include "emg/synth.hpp"

using namespace scincus;

namespace {

core::EmgRecording make_record(double duration_s) {
  emg::SynthOptions o;  // 8 channels, 10 kHz, 10 dB, 2 Hz bursts at 35 % duty
  o.duration_s = duration_s;
  return emg::render_emg(o, emg::rhythmic_bursts(o));
}

const core::EmgRecording& record() {
  static const core::EmgRecording recording = make_record(10.0);
  return recording;
}

void report(benchmark::State& state, const core::EmgRecording& r) {
  const double samples = double(r.samples.size());
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(samples));
  // Real-time factor: seconds of the 8-channel record processed per second of run time.
  state.counters["realtime_x"] = benchmark::Counter(double(r.sample_count()) / r.fs_hz,
                                                    benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Pipeline(benchmark::State& state) {
  const auto& r = record();
  emg::BurstOptions options;
  options.method = emg::Method(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  state.SetLabel(std::string(emg::to_string(options.method)));
  report(state, r);
}
BENCHMARK(BM_Pipeline)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// A 60 s record (4.8 M samples, 4.8 MB per channel array): the per-channel arrays no longer fit
// in cache, so this measures the memory-bound regime of long recordings.
void BM_PipelineLongRecord(benchmark::State& state) {
  static const core::EmgRecording r = make_record(60.0);
  emg::BurstOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineLongRecord)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// What the long-window statistic for weak bursts costs on the hum record (default settings with
// it off, against BM_PipelineHumRemoved).
void BM_PipelineHumRemovedNoLongWindow(benchmark::State& state);

// What the default ECG spike rule costs (threshold method, rule off).
void BM_PipelineNoSpikeRule(benchmark::State& state) {
  const auto& r = record();
  emg::BurstOptions options;
  options.spike_reject_hz = 0;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineNoSpikeRule)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// A record with 50 Hz hum (3× the noise SD) and its 2nd and 3rd harmonics at a third of that
// (added below): the default settings find the lines on every channel and subtract them.
const core::EmgRecording& hum_record() {
  static const core::EmgRecording recording = [] {
    emg::SynthOptions o;
    o.duration_s = 10.0;
    o.hum_hz = 50.0;
    auto r = emg::render_emg(o, emg::rhythmic_bursts(o));
    for (int c = 0; c < r.channel_count(); ++c) {
      for (Eigen::Index i = 0; i < Eigen::Index(r.sample_count()); ++i) {
        const double t = double(i) / r.fs_hz;
        r.samples(c, i) += o.noise_sd * (std::sin(2 * core::kPi * 100.0 * t + 0.3 * c) +
                                         std::sin(2 * core::kPi * 150.0 * t + 1.1));
      }
    }
    return r;
  }();
  return recording;
}

// Default settings (mains auto) on the hum record: detection, frequency refinement and sinusoid
// subtraction of three lines per channel, then the usual pipeline.
void BM_PipelineHumRemoved(benchmark::State& state) {
  const auto& r = hum_record();
  emg::BurstOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineHumRemoved)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_PipelineHumRemovedNoLongWindow(benchmark::State& state) {
  const auto& r = hum_record();
  emg::BurstOptions options;
  options.long_window_ms = 0;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineHumRemovedNoLongWindow)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// What the low-frequency test for candidates the spike rule rejects costs (it off, against
// BM_PipelineHumRemoved).
void BM_PipelineHumRemovedNoLowFrequency(benchmark::State& state) {
  const auto& r = hum_record();
  emg::BurstOptions options;
  options.low_frequency_bursts = false;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineHumRemovedNoLowFrequency)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

// The same record through the notch method (--config hum_method = "notch": three notches at
// Q = 100, 4.4 s of padding per end, the hum fit at each end).
void BM_PipelineHumNotched(benchmark::State& state) {
  const auto& r = hum_record();
  emg::BurstOptions options;
  options.hum_method = emg::HumMethod::notch;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineHumNotched)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// What the spectral check costs on a record without hum: mains none against the default auto.
void BM_PipelineMainsNone(benchmark::State& state) {
  const auto& r = record();
  emg::BurstOptions options;
  options.notch = emg::Mains::none;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineMainsNone)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void BM_PipelineNoRefineNoSpectra(benchmark::State& state) {
  const auto& r = record();
  emg::BurstOptions options;
  options.refine = false;
  options.median_frequency = false;
  for (auto _ : state) benchmark::DoNotOptimize(emg::analyze_emg(r, options));
  report(state, r);
}
BENCHMARK(BM_PipelineNoRefineNoSpectra)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// The band-pass alone by order (what a steeper filter costs).
void BM_BandpassFiltfilt(benchmark::State& state) {
  const auto& r = record();
  const auto sos =
      emg::butterworth(emg::FilterKind::bandpass, int(state.range(0)), 20, 450, r.fs_hz);
  std::vector<double> x(r.samples.row(0).data(), r.samples.row(0).data() + r.sample_count());
  for (auto _ : state) {
    auto y = x;
    emg::sosfiltfilt(sos, y, emg::settling_samples(sos), emg::Padding::even);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * r.sample_count());
}
BENCHMARK(BM_BandpassFiltfilt)
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
