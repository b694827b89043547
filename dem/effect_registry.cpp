// The checked-in table of effects. Kernel rows choose the contact kernel variant at set-up; the
// other rows build effect objects that run in their phase (dem/step.hpp).
#include "dem/effect_registry.hpp"

#include <array>

#include "dem/intruders.hpp"

namespace scincus::dem {
namespace {

bool hertz(const Scene& s) {
  return s.contact.normal == NormalModel::hertz;
}
bool linear(const Scene& s) {
  return s.contact.normal == NormalModel::linear;
}
bool coulomb(const Scene& s) {
  return s.contact.tangential == TangentialModel::coulomb;
}
bool cundall(const Scene& s) {
  return s.contact.tangential == TangentialModel::cundall;
}
bool rotation(const Scene& s) {
  return s.contact.rotation;
}
bool walls(const Scene& s) {
  const auto& c = s.container;
  return c.floor || c.ceiling || c.walls_x || c.walls_y;
}
bool gravity(const Scene& s) {
  return s.gravity.has_value();
}
bool rods(const Scene& s) {
  return !s.intruders.empty();
}
bool swimmer(const Scene& s) {
  return s.swimmer.has_value();
}
bool grid(const Scene& s) {
  return s.recorders.granular_temperature_grid;
}

const std::array<EffectRow, 10> kRegistry{{
    {"HertzNormal", EffectKind::kernel, Phase::pair_forces, hertz, nullptr, false, false,
     "F_n = k d^3/2 - G_n v_n d^1/2, never attractive"},
    {"LinearNormal", EffectKind::kernel, Phase::pair_forces, linear, nullptr, false, false,
     "F_n = k d - G_n v_n, never attractive"},
    {"CoulombFriction", EffectKind::kernel, Phase::pair_forces, coulomb, nullptr, false, false,
     "F_t = -mu F_n t (sliding, no static friction)"},
    {"CundallHistory", EffectKind::kernel, Phase::pair_forces, cundall, nullptr, false, false,
     "F_t = -min(k_t |xi|, mu F_n) xi^, xi = integral of v_t, kept across list rebuilds"},
    {"ParticleRotation", EffectKind::kernel, Phase::kick_drift, rotation, nullptr, false, false,
     "grain angular velocity integrated; contacts apply torques"},
    {"Walls", EffectKind::force, Phase::wall_forces, walls, make_walls, true, false,
     "container planes (one effect per declared wall)"},
    {"Gravity", EffectKind::force, Phase::body_forces, gravity, make_gravity, true, true,
     "m g on every grain"},
    {"RodDrag", EffectKind::motion, Phase::intruder_forces, rods, make_rods, false, false,
     "rigid rods dragged at constant velocity; grain forces on them recorded"},
    {"Swimmer", EffectKind::motion, Phase::intruder_forces, swimmer, make_swimmer, false, false,
     "segmented body, wave-driven joints, free position and heading, joint torques"},
    {"GranularTemperatureGrid", EffectKind::recorder, Phase::record, grid,
     make_granular_temperature_grid, false, false,
     "mean flow and granular temperature per grid cell"},
}};

}  // namespace

std::span<const EffectRow> effect_registry() {
  return kRegistry;
}

SetupContext setup_context(const Scene& scene, double bed_surface_z_m) {
  SetupContext setup;
  setup.bed_surface_z_m = bed_surface_z_m;
  if (scene.gravity && scene.gravity->acceleration_m_s2.size() == 3) {
    const auto& g = scene.gravity->acceleration_m_s2;
    setup.gravity_m_s2 = {g[0], g[1], g[2]};
  }
  return setup;
}

SetupContext setup_context(const Scene& scene, const Particles& grains) {
  return setup_context(scene, bed_surface_z(grains));
}

void assemble_run_effects(const Scene& scene, Engine& engine, const SetupContext& setup) {
  for (const EffectRow& row : kRegistry) {
    if (row.assembled_by_engine || !row.make || !row.declared(scene)) continue;
    for (auto& effect : row.make(scene, engine, setup)) engine.add_effect(std::move(effect));
  }
}

}  // namespace scincus::dem
