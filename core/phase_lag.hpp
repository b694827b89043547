#pragma once
// Neuromechanical phase lag per electrode position: measured (EMG) and predicted (models). Fields
// are listed once, in visit_fields (core/record_fields.hpp).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/record_fields.hpp"
#include "core/side.hpp"

namespace scincus::core {

struct PhaseLagRow {
  double s_m = 0.0;
  double s_svl = 0.0;
  Side side = Side::left;
  int n_cycles = 0;                                                 // cycles behind the mean
  double measured_mean = std::numeric_limits<double>::quiet_NaN();  // cycles, in (−0.5, 0.5]
  double measured_sd = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> predicted_rft;  // cycles
  std::optional<double> predicted_dem;

  template <class Visitor>
  static void visit_fields(Visitor&& v) {
    using R = PhaseLagRow;
    v(FieldInfo{.key = "s_m", .unit = "m", .doc = "electrode position from the snout"}, &R::s_m);
    v(FieldInfo{.key = "s_svl", .unit = "SVL", .doc = "the same, in snout-vent lengths"},
      &R::s_svl);
    v(FieldInfo{.key = "side", .doc = "0 = left, 1 = right on disk"}, &R::side);
    v(FieldInfo{.key = "n_cycles", .doc = "cycles behind the mean"}, &R::n_cycles);
    v(FieldInfo{.key = "measured_mean",
                .unit = "cycles",
                .doc = "(t_onset - t_max_convex)/T in (-0.5, 0.5], circular mean"},
      &R::measured_mean);
    v(FieldInfo{.key = "measured_sd", .unit = "cycles", .doc = "circular SD"}, &R::measured_sd);
    v(FieldInfo{.key = "predicted_rft", .unit = "cycles", .doc = "RFT model (NaN where absent)"},
      &R::predicted_rft);
    v(FieldInfo{.key = "predicted_dem", .unit = "cycles", .doc = "DEM model (NaN where absent)"},
      &R::predicted_dem);
  }
};

using PhaseLagTable = std::vector<PhaseLagRow>;

}  // namespace scincus::core
