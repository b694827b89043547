#pragma once
// Steady rod drags on the rod-speed slabs (dem/scenes/tiny_rod_speed.toml, rod_speed_deep.toml),
// shared by the depth test (intruder_test.cpp) and the slow speed test (rod_speed_test.cpp).
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dem/bed.hpp"
#include "dem/lammps_import.hpp"
#include "dem/simulation.hpp"
#include "tests/support/test_support.hpp"

namespace scincus::dem::testing {

inline std::filesystem::path dem_scene_path(const std::string& name) {
  return scincus::testing::source_dir() / "dem" / "scenes" / name;
}

// A slab prepared once per scene file (and bed seed, 0: the scene's own) and shared by its drags.
struct SpeedBed {
  SpeedBed(const std::string& name, unsigned seed) : scene(load_scene(dem_scene_path(name))) {
    if (seed != 0) scene.bed.seed = seed;
    grains = prepare_bed(scene, generate_grains(scene), 1).grains;
  }
  Scene scene;
  Particles grains;
};
inline const SpeedBed& speed_bed(const std::string& name, unsigned seed = 0) {
  static std::map<std::pair<std::string, unsigned>, SpeedBed> beds;
  const auto key = std::make_pair(name, seed);
  auto it = beds.find(key);
  if (it == beds.end()) it = beds.emplace(key, SpeedBed(name, seed)).first;
  return it->second;
}

// Drag opposing the motion over the steady part of one drag: the first `settle_m` of travel is
// the start-up transient; the rest is block-averaged (10 blocks) for the mean and its error. The
// run must pass the overlap gate (p99 ≤ 1 % of a radius, the maximum below 5 %).
inline SeriesMean steady_drag(const std::string& scene, double speed_m_s, double travel_m = 0.022,
                              double settle_m = 0.01, double depth_m = 0.0, unsigned seed = 0) {
  const SpeedBed& bed = speed_bed(scene, seed);
  Scene s = bed.scene;
  s.intruders[0].speed_m_s = speed_m_s;
  if (depth_m > 0.0) s.intruders[0].depth_m = depth_m;
  s.run.duration_s = travel_m / speed_m_s;
  RunOptions options;
  options.threads = 1;
  const RunResult r = run_scene_on(s, bed.grains, options);
  EXPECT_LE(r.overlap_p99_over_radius, 0.01);
  EXPECT_LT(r.max_overlap_over_radius, 0.05);
  std::vector<double> drag;
  for (const auto& f : r.intruders.at(0).forces_n) drag.push_back(-f.x);
  return block_mean(r.intruders[0].times_s, drag, settle_m / speed_m_s, 10);
}

}  // namespace scincus::dem::testing
