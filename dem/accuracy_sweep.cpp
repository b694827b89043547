#include "dem/accuracy_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "dem/bed.hpp"
#include "dem/contact.hpp"
#include "dem/engine.hpp"
#include "dem/scene.hpp"

namespace scincus::dem {
namespace {

struct Collision {
  double duration_s = 0.0, max_overlap_m = 0.0;
  double cpu_s = 0.0;  // of the steps alone (not the engine's set-up)
};

// Two grains approaching head-on at `speed` in an empty, gravity-free box with G_n = 0, μ = 0.
Collision collide(double dt_fraction, double speed) {
  Scene scene;
  scene.file = "accuracy sweep";
  scene.species.push_back(SpeciesSettings{});
  scene.species[0].g_n = 0.0;
  scene.species[0].mu = 0.0;
  scene.container.size_m = {0.1, 0.1, 0.1};
  scene.container.floor = scene.container.walls_x = scene.container.walls_y = false;
  scene.run.expected_speed_m_s = speed;
  const double r = 0.5 * scene.species[0].diameter_m;
  Particles grains;
  grains.add(0.05 - r, 0.05, 0.05, r, 0, scene.species[0].density_kg_m3);
  grains.add(0.05 + r, 0.05, 0.05, r, 0, scene.species[0].density_kg_m3);
  grains.vx = {0.5 * speed, -0.5 * speed};
  EngineOptions options;
  options.dt_s = dt_fraction * scene_collision_time(scene);
  options.skin_m = scene_skin(scene);
  options.threads = 1;
  Engine engine(scene, std::move(grains), options);
  // Contact starts and ends where the gap crosses zero; interpolating each crossing within its
  // step keeps the duration error from being the step count's rounding.
  Collision c;
  double t_in = -1.0,
         last_gap = std::abs(engine.particles().x[1] - engine.particles().x[0]) - 2 * r;
  const double start = core::thread_cpu_seconds();
  for (int step = 1; step < 1000000; ++step) {
    engine.step();
    const auto& q = engine.particles();
    const double gap = std::abs(q.x[1] - q.x[0]) - 2 * r;
    auto crossing = [&] { return (step - 1 + last_gap / (last_gap - gap)) * engine.dt(); };
    if (gap < 0.0) {
      if (t_in < 0.0) t_in = crossing();
      c.max_overlap_m = std::max(c.max_overlap_m, -gap);
    } else if (t_in >= 0.0) {
      c.duration_s = crossing() - t_in;
      break;
    }
    last_gap = gap;
  }
  c.cpu_s = core::thread_cpu_seconds() - start;
  return c;
}

}  // namespace

core::AccuracySweep time_step_accuracy_sweep(bool quick) {
  const double speed = 0.5;  // m/s: a fast grain impact in a dragged bed
  const SpeciesSettings glass;
  const double r = 0.5 * glass.diameter_m;
  const double mass = glass.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double m_eff = 0.5 * mass;
  const double t_c = hertz_collision_time(m_eff, glass.k, speed);
  const double overlap = hertz_max_overlap(m_eff, glass.k, speed);
  core::AccuracySweep sweep;
  sweep.module = "dem";
  sweep.title = "time step (head-on elastic collision of two 3 mm glass grains at 0.5 m/s)";
  sweep.error_label = "max relative error of overlap and duration";
  sweep.cost_label = "CPU µs per collision";
  sweep.reference =
      fmt::format("the analytic Hertz solution: δ_max = {:.4g} m, t_c = {:.4g} s (dem/contact.hpp)",
                  overlap, t_c);
  sweep.details = "dem.md";
  const RunSettings defaults;
  const std::vector<double> fractions = quick ? std::vector<double>{0.2, 0.1, 0.05, 0.02}
                                              : std::vector<double>{0.2, 0.1, 0.05, 0.02, 0.01};
  for (const double fraction : fractions) {
    const int repeats = quick ? 5 : 50;
    Collision c;
    double seconds = 0.0;
    for (int i = 0; i < repeats; ++i) {
      c = collide(fraction, speed);
      seconds += c.cpu_s / repeats;
    }
    core::AccuracyPoint point;
    point.setting = fmt::format("dt = t_c/{:g}", 1.0 / fraction);
    point.error =
        std::max(std::abs(c.max_overlap_m / overlap - 1.0), std::abs(c.duration_s / t_c - 1.0));
    point.cost = 1e6 * seconds;
    point.is_default = std::abs(fraction - defaults.dt_fraction) < 1e-12;
    sweep.points.push_back(point);
  }
  return sweep;
}

}  // namespace scincus::dem
