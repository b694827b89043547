#pragma once
// Internal to dem/: what the intruder files share — the body–box contact kernels
// (dem/body_contacts.cpp), the rod (dem/rod.cpp) and the swimmer (dem/swimmer.cpp) — for the
// set-up helpers of dem/intruders.hpp (dem/intruders.cpp). Not included outside dem/.
#include <cmath>
#include <vector>

#include "dem/intruders.hpp"

namespace scincus::dem {

// A box lying flat (one axis vertical), turned by `angle` about z; at rest.
inline BodyBox horizontal_box(Vec3 centre, double angle, double length, double width,
                              double height) {
  BodyBox b;
  b.centre = centre;
  b.axis[0] = {std::cos(angle), std::sin(angle), 0.0};
  b.axis[1] = {-std::sin(angle), std::cos(angle), 0.0};
  b.axis[2] = {0.0, 0.0, 1.0};
  b.half = {0.5 * length, 0.5 * width, 0.5 * height};
  return b;
}

// Grain–box contacts of a set of boxes (dem/body_contacts.cpp): the grain forces are added, the
// body forces and torques (about each box centre) returned, and δ/r of each contact listed in
// the last argument.
using BodyContactFn = void (*)(Engine&, const std::vector<BodyBox>&, std::vector<Vec3>&,
                               std::vector<Vec3>&, std::vector<double>&);
// The kernel variant for the scene's contact law (Coulomb where the grains use the Cundall
// spring).
BodyContactFn choose_body_contacts(const Scene& scene);

// The rod's geometry at t = 0 and its checks (dem/rod.cpp); InputError naming the key when the
// rod would leave the box over the drag.
BodyBox rod_box(const Scene& scene, const IntruderSettings& rod, double surface_z);

// The swimmer's segment boxes at t = 0 (dem/swimmer.cpp); InputError when one starts outside
// the box.
std::vector<BodyBox> swimmer_start_boxes(const Scene& scene, double surface_z);
// The largest speed of a swimmer segment corner in the body frame over one cycle at full
// amplitude, plus the wave speed λ f (dem/intruders.hpp, scene_body_speed).
double swimmer_surface_speed(const SwimmerSettings& swimmer);

}  // namespace scincus::dem
