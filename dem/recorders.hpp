#pragma once
// Recorder results the run writes out.
#include <array>
#include <vector>

#include "dem/engine.hpp"

namespace scincus::dem {

// Mean flow and granular temperature per cell (x fastest), averaged over the samples.
struct FlowGrid {
  std::array<int, 3> cells{1, 1, 1};
  std::vector<double> count;                      // mean grains per cell
  std::vector<double> mean_vx, mean_vy, mean_vz;  // m/s
  std::vector<double> temperature;                // m²/s², (1/3) <|v − <v>|²>
};
const FlowGrid* flow_grid(Engine& engine);  // nullptr when not declared

}  // namespace scincus::dem
