#pragma once
// Neuromechanical phase lag per electrode position: measured (EMG) and predicted (models).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/side.hpp"

namespace scincus::core {

struct PhaseLagRow {
  double s_m = 0.0;
  double s_svl = 0.0;
  Side side = Side::left;
  int n_cycles = 0;  // cycles behind the mean
  double measured_mean = std::numeric_limits<double>::quiet_NaN();  // cycles, in (−0.5, 0.5]
  double measured_sd = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> predicted_rft;  // cycles
  std::optional<double> predicted_dem;
};

using PhaseLagTable = std::vector<PhaseLagRow>;

}  // namespace scincus::core
