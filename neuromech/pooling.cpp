#include "neuromech/pooling.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "core/phase.hpp"
#include "neuromech/phase_lags.hpp"

namespace scincus::neuromech {

std::vector<PooledLag> pool_phase_lags(const std::vector<TrialLags>& trials,
                                       const PoolingOptions& options) {
  struct Site {
    double s_svl;
    core::Side side;
    std::map<std::string, std::vector<double>> animal_trial_means;
    std::vector<double> predictions;
    int n_trials = 0, n_cycles = 0;
  };
  std::vector<Site> sites;
  for (const auto& trial : trials) {
    for (const auto& row : trial.table) {
      if (row.n_cycles <= 0 || !std::isfinite(row.measured_mean)) continue;
      auto it = std::find_if(sites.begin(), sites.end(), [&](const Site& site) {
        return site.side == row.side &&
               std::abs(site.s_svl - row.s_svl) <= options.position_tolerance_svl;
      });
      if (it == sites.end()) {
        sites.push_back({row.s_svl, row.side, {}, {}, 0, 0});
        it = sites.end() - 1;
      }
      it->animal_trial_means[trial.animal].push_back(row.measured_mean);
      if (row.predicted_rft) it->predictions.push_back(*row.predicted_rft);
      it->n_trials += 1;
      it->n_cycles += row.n_cycles;
    }
  }
  std::sort(sites.begin(), sites.end(), [](const Site& a, const Site& b) {
    return a.side != b.side ? a.side < b.side : a.s_svl < b.s_svl;
  });
  std::vector<PooledLag> pooled;
  for (const auto& site : sites) {
    std::vector<double> animal_means;
    for (const auto& [animal, means] : site.animal_trial_means) {
      animal_means.push_back(circular_stats(means).mean);
    }
    const auto across = circular_stats(animal_means);
    PooledLag lag;
    lag.s_svl = site.s_svl;
    lag.side = site.side;
    lag.mean = across.mean;
    lag.sd_across_animals = across.sd;
    lag.n_animals = across.n;
    lag.n_trials = site.n_trials;
    lag.n_cycles = site.n_cycles;
    if (!site.predictions.empty()) lag.predicted_rft_mean = circular_stats(site.predictions).mean;
    pooled.push_back(lag);
  }
  return pooled;
}

}  // namespace scincus::neuromech
