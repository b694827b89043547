// Accuracy versus time: rod drag force and swimmer η against the time-step fraction, the Verlet
// skin and the bed size, with the run time of each. A plain driver (whole runs, not a kernel).
//
//   bench_dem_accuracy [SOURCE_DIR]   (SOURCE_DIR holds dem/scenes; default: the build's source)
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/progress.hpp"
#include "dem/simulation.hpp"

using namespace scincus::dem;

namespace {

struct Timed {
  RunResult result;
  double wall_s;
};

Timed timed_run(const Scene& s, const Particles& grains) {
  RunOptions options;
  options.threads = 1;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = run_scene_on(s, grains, options);
  return {std::move(r),
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path source = argc > 1 ? argv[1] : SCINCUS_SOURCE_DIR;
  scincus::core::Progress::set_enabled_override(0);
  // Rod drag (tiny_rod_drag.toml: 2100 grains, rod 30 x 8 x 8 mm at 11.5 mm, psi = 90°).
  const Scene rod = load_scene(source / "dem/scenes/tiny_rod_drag.toml");
  const Particles bed = prepare_bed(rod, generate_grains(rod), 1).grains;
  std::printf("rod drag, %zu grains, 0.08 s at 0.1 m/s\n", bed.size());
  std::printf("%-12s %-10s %-14s %-14s %-10s\n", "dt_fraction", "skin/d", "F_perp_N", "max_overlap",
              "wall_s");
  for (double fraction : {0.1, 0.05, 0.025}) {
    for (double skin : {0.1, 0.2, 0.4}) {
      if (fraction != 0.05 && skin != 0.2) continue;
      Scene s = rod;
      s.intruders[0].depth_m = 0.0115;
      s.run.dt_fraction = fraction;
      s.run.skin_over_diameter = skin;
      const Timed t = timed_run(s, bed);
      const DragRow row = drag_components(t.result.intruders.at(0), 0.0115);
      std::printf("%-12.3f %-10.2f %-14.5f %-14.5f %-10.2f\n", fraction, skin, row.f_perp_n,
                  t.result.max_overlap_over_radius, t.wall_s);
    }
  }
  // Swimmer (tiny_swimmer.toml: 8 segments in 6 mm plastic).
  const Scene swim = load_scene(source / "dem/scenes/tiny_swimmer.toml");
  const Particles swim_bed = prepare_bed(swim, generate_grains(swim), 1).grains;
  std::printf("\nswimmer, %zu grains, %.2f s\n", swim_bed.size(), swim.run.duration_s);
  std::printf("%-12s %-10s %-10s\n", "dt_fraction", "eta", "wall_s");
  for (double fraction : {0.1, 0.05, 0.025}) {
    Scene s = swim;
    s.run.dt_fraction = fraction;
    const Timed t = timed_run(s, swim_bed);
    std::printf("%-12.3f %-10.4f %-10.2f\n", fraction, t.result.swimmer->eta, t.wall_s);
  }
  return 0;
}
