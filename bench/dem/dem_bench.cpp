// DEM throughput on a settled bed of 20 000 bidisperse 3.0/3.4 mm glass beads (REFERENCE.md §4
// coefficients), Hertz + Coulomb, rotation on; 1 and 2 threads; the Cundall variant; the cost of
// each effect (the same bed with one effect removed). The bed is prepared once and cached beside
// this executable (dem_bench_bed_20000.h5).
//
//   bench_dem --benchmark_counters_tabular=true
#include <unistd.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "dem/bed.hpp"
#include "dem/engine.hpp"

namespace scincus::dem {
namespace {

Scene bench_scene() {
  Scene s;
  s.file = "bench";
  SpeciesSettings small;
  small.name = "glass_3.0";
  small.diameter_m = 3.0e-3;
  small.number_fraction = 0.5;
  SpeciesSettings large = small;
  large.name = "glass_3.4";
  large.diameter_m = 3.4e-3;
  s.species = {small, large};
  s.container.size_m = {0.10, 0.10, 0.20};
  s.gravity = GravitySettings{};
  s.bed.count = 20000;
  s.bed.seed = 1;
  s.bed.settle_ke_per_grain_j = 1e-9;
  s.bed.max_settle_s = 1.0;
  return s;
}

std::filesystem::path cache_path() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return (ec ? std::filesystem::current_path() : exe.parent_path()) / "dem_bench_bed_20000.h5";
}

const Particles& settled_bed() {
  static const Particles bed = [] {
    const Scene s = bench_scene();
    const auto path = cache_path();
    if (std::filesystem::exists(path)) return read_bed(path, s);
    const PrepareResult r = prepare_bed(s, generate_grains(s), 0);
    write_bed(path, r.grains, s, r.packing_fraction);
    return read_bed(path, s);
  }();
  return bed;
}

enum Variant { kFull, kCundall, kNoRotation, kNoFriction, kNoWalls, kNoGravity };

void BM_Step(benchmark::State& state) {
  Scene s = bench_scene();
  const auto variant = Variant(state.range(1));
  if (variant == kCundall) s.contact.tangential = TangentialModel::cundall;
  if (variant == kNoRotation) s.contact.rotation = false;
  if (variant == kNoFriction) s.contact.tangential = TangentialModel::none;
  if (variant == kNoWalls) {
    s.container.floor = s.container.walls_x = s.container.walls_y = false;
  }
  if (variant == kNoGravity) s.gravity.reset();
  EngineOptions options;
  options.dt_s = scene_time_step(s);
  options.skin_m = scene_skin(s);
  options.threads = int(state.range(0));
  Engine engine(s, settled_bed(), options);
  engine.run(50);  // lists built, history filled
  const std::int64_t builds = engine.neighbour_builds();
  for (auto _ : state) engine.step();
  const double n = double(engine.particles().size());
  state.SetItemsProcessed(std::int64_t(double(state.iterations()) * n));
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(double(state.iterations()) * n, benchmark::Counter::kIsRate);
  state.counters["bytes_per_particle"] = double(engine.memory_bytes()) / n;
  state.counters["pairs_per_particle"] = double(engine.listed_pairs()) / n;
  state.counters["contacts_per_particle"] = double(engine.contacts()) / n;
  state.counters["rebuilds"] = double(engine.neighbour_builds() - builds);
}
// Arguments: threads, variant.
BENCHMARK(BM_Step)
    ->ArgNames({"threads", "variant"})
    ->Args({1, kFull})
    ->Args({2, kFull})
    ->Args({1, kCundall})
    ->Args({2, kCundall})
    ->Args({1, kNoRotation})
    ->Args({1, kNoFriction})
    ->Args({1, kNoWalls})
    ->Args({1, kNoGravity})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

}  // namespace
}  // namespace scincus::dem

BENCHMARK_MAIN();
