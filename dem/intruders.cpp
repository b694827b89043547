// Set-up helpers for the intruders of dem/intruders.hpp: the bed surface they are placed from,
// the boxes they start in and the largest body speed. The contact kernels are in
// dem/body_contacts.cpp, the rod in dem/rod.cpp, the swimmer in dem/swimmer.cpp.
#include "dem/intruders.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "dem/intruders_internal.hpp"

namespace scincus::dem {

double bed_surface_z(const Particles& grains) {
  if (grains.size() == 0) return 0.0;
  double d_max = 0.0;
  for (double r : grains.radius) d_max = std::max(d_max, 2.0 * r);
  const double column = 2.0 * d_max;
  std::map<std::pair<long, long>, double> top;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const std::pair<long, long> key{long(std::floor(grains.x[i] / column)),
                                    long(std::floor(grains.y[i] / column))};
    const double h = grains.z[i] + grains.radius[i];
    auto [it, fresh] = top.emplace(key, h);
    if (!fresh) it->second = std::max(it->second, h);
  }
  double sum = 0.0;
  for (const auto& [key, h] : top) sum += h;
  return sum / double(top.size());
}

std::vector<BodyBox> initial_intruder_boxes(const Scene& scene, double surface_z) {
  std::vector<BodyBox> boxes;
  for (const auto& rod : scene.intruders) boxes.push_back(rod_box(scene, rod, surface_z));
  if (scene.swimmer) {
    for (const auto& b : swimmer_start_boxes(scene, surface_z)) boxes.push_back(b);
  }
  return boxes;
}

double scene_body_speed(const Scene& scene) {
  double speed = 0.0;
  for (const auto& rod : scene.intruders) speed = std::max(speed, std::abs(rod.speed_m_s));
  if (!scene.swimmer) return speed;
  return std::max(speed, swimmer_surface_speed(*scene.swimmer));
}

}  // namespace scincus::dem
