#pragma once
// The effects a scene can declare, as one checked-in table (dem/effect_registry.cpp): name, kind,
// phase, when the scene declares it, and its factory. Adding an effect is one file plus one row.
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "dem/engine.hpp"

namespace scincus::dem {

enum class EffectKind {
  kernel,    // selects the contact kernel variant (no object of its own)
  force,     // adds forces in a force phase
  motion,    // moves a body
  recorder,  // samples the state
};

struct EffectRow {
  const char* name;
  EffectKind kind;
  Phase phase;
  bool (*declared)(const Scene&);
  // Builds the effect objects (nullptr for kernel rows).
  std::vector<std::unique_ptr<Effect>> (*make)(const Scene&, Engine&, const SetupContext&);
  bool assembled_by_engine;  // walls and gravity: the engine builds them; intruders and recorders
                             // are built by the run (they need the bed surface)
  // Gravity: a listed body force (applied by Engine::compute_forces), that Engine::step adds
  // inside the closing half kick instead (SetupContext::gravity_m_s2; one pass over the grains).
  bool in_closing_kick;
  const char* doc;
};

std::span<const EffectRow> effect_registry();

// The set-up context of a scene on a bed whose surface is at `bed_surface_z_m`, and on `grains`
// (their bed_surface_z). The gravity is the scene's (zero without).
SetupContext setup_context(const Scene& scene, double bed_surface_z_m);
SetupContext setup_context(const Scene& scene, const Particles& grains);

// Builds the run-level effects (intruders, swimmer, recorders) that the scene declares, in table
// order, and adds them to the engine.
void assemble_run_effects(const Scene& scene, Engine& engine, const SetupContext& setup);

// Factories (one file each).
std::vector<std::unique_ptr<Effect>> make_walls(const Scene& scene, Engine& engine,
                                                const SetupContext& setup);
std::vector<std::unique_ptr<Effect>> make_gravity(const Scene& scene, Engine& engine,
                                                  const SetupContext& setup);
std::vector<std::unique_ptr<Effect>> make_rods(const Scene& scene, Engine& engine,
                                               const SetupContext& setup);
std::vector<std::unique_ptr<Effect>> make_swimmer(const Scene& scene, Engine& engine,
                                                  const SetupContext& setup);
std::vector<std::unique_ptr<Effect>> make_granular_temperature_grid(const Scene& scene,
                                                                    Engine& engine,
                                                                    const SetupContext& setup);

}  // namespace scincus::dem
