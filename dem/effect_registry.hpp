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
  std::vector<std::unique_ptr<Effect>> (*make)(const Scene&, Engine&);
  bool assembled_by_engine;  // walls and gravity: the engine builds them; intruders and recorders
                             // are built by the run (they need the bed surface)
  const char* doc;
};

std::span<const EffectRow> effect_registry();

// Builds the run-level effects (intruders, swimmer, recorders) that the scene declares, in table
// order, and adds them to the engine.
void assemble_run_effects(const Scene& scene, Engine& engine);

// Factories (one file each).
std::vector<std::unique_ptr<Effect>> make_walls(const Scene& scene, Engine& engine);
std::vector<std::unique_ptr<Effect>> make_gravity(const Scene& scene, Engine& engine);
std::vector<std::unique_ptr<Effect>> make_rods(const Scene& scene, Engine& engine);
std::vector<std::unique_ptr<Effect>> make_swimmer(const Scene& scene, Engine& engine);
std::vector<std::unique_ptr<Effect>> make_granular_temperature_grid(const Scene& scene,
                                                                    Engine& engine);

}  // namespace scincus::dem
