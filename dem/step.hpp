#pragma once
// The fixed step skeleton. Effects register into the phases they need once, at set-up (from the
// scene, through dem/effect_registry.cpp), run in declaration order within a phase, and the set is
// frozen for the run. One step of length dt:
//
//   step():
//     kick_drift         v += dt/2 · F/m, ω += dt/2 · T/I (rotation declared), x += dt · v
//                        (the largest displacement since the last neighbour build is tracked here)
//     neighbours         if max displacement > skin/2: reorder particles by cell, rebuild the cell
//                        and Verlet lists, carry the Cundall history over to the new pair list
//     intruder_motion    prescribed bodies move (rod), the swimmer takes its shape at t + dt
//     pair_forces        grain–grain contacts, one kernel variant chosen at set-up:
//                        both grains of a pair at once, summed in one fixed order for any
//                        number of threads (dem/engine.hpp, "Determinism")
//     wall_forces        container planes (each declared wall)
//     body_forces        gravity (declared); step() adds it inside the kick loop below (one
//                        pass over the grains), compute_forces() applies it here
//     intruder_forces    grain–body contacts (declared intruders, swimmer)
//     kick               F += m g (gravity declared), v += dt/2 · F/m, ω += dt/2 · T/I
//     intruder_dynamics  swimmer Newton–Euler (free position and heading), joint torques
//     record             recorders (declared), at their own intervals
//     safety             NaN / kinetic-energy blow-up check (every 100 steps)
#include <array>
#include <string_view>

namespace scincus::dem {

enum class Phase {
  kick_drift,
  neighbours,
  intruder_motion,
  pair_forces,
  wall_forces,
  body_forces,
  intruder_forces,
  kick,
  intruder_dynamics,
  record,
  safety,
};
inline constexpr int kPhaseCount = 11;

inline constexpr std::array<std::string_view, kPhaseCount> kPhaseNames{
    "kick_drift",        "neighbours",  "intruder_motion", "pair_forces",
    "wall_forces",       "body_forces", "intruder_forces", "kick",
    "intruder_dynamics", "record",      "safety"};

inline std::string_view to_string(Phase phase) {
  return kPhaseNames[int(phase)];
}

}  // namespace scincus::dem
