#pragma once
// Pooling phase lags across trials and animals: per electrode (side and position in SVL), the
// circular mean of each animal's trial means, then the circular mean of the animal means with the
// SD across animals — each animal counts once however many trials it swam.
#include <string>
#include <vector>

#include "core/phase_lag.hpp"

namespace scincus::neuromech {

struct TrialLags {
  std::string animal;
  std::string trial;
  core::PhaseLagTable table;
};

struct PooledLag {
  double s_svl = 0.0;
  core::Side side = core::Side::left;
  double mean = std::numeric_limits<double>::quiet_NaN();  // mean of animal means, cycles
  double sd_across_animals = std::numeric_limits<double>::quiet_NaN();
  int n_animals = 0;
  int n_trials = 0;
  int n_cycles = 0;
  std::optional<double> predicted_rft_mean;  // mean of the trials' predictions
};

struct PoolingOptions {
  double position_tolerance_svl = 0.01;  // electrodes closer than this are the same site

  template <class V>
  void visit(V& v) {
    v("position_tolerance_svl", position_tolerance_svl,
      "electrodes of different trials closer than this (SVL) are pooled as one site");
  }
};

std::vector<PooledLag> pool_phase_lags(const std::vector<TrialLags>& trials,
                                       const PoolingOptions& options = {});

}  // namespace scincus::neuromech
