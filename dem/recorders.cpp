// Recorders the scene may declare (their cost is paid only when declared).
#include <cmath>

#include "dem/effect_registry.hpp"
#include "dem/recorders.hpp"

namespace scincus::dem {
namespace {

class GranularTemperatureGrid final : public Effect {
 public:
  GranularTemperatureGrid(const Scene& scene) : interval_(scene.recorders.interval_s) {
    for (int d = 0; d < 3; ++d) {
      cells_[d] = int(scene.recorders.grid_cells[std::size_t(d)]);
      length_[d] = scene.container.size_m[std::size_t(d)] / cells_[d];
    }
    const std::size_t n = std::size_t(cells_[0]) * cells_[1] * cells_[2];
    grid_.count.assign(n, 0.0);
    for (auto* v : {&grid_.mean_vx, &grid_.mean_vy, &grid_.mean_vz, &grid_.temperature}) {
      v->assign(n, 0.0);
    }
    sum2_.assign(n, 0.0);
    grid_.cells = {cells_[0], cells_[1], cells_[2]};
  }
  std::string_view name() const override { return "GranularTemperatureGrid"; }
  Phase phase() const override { return Phase::record; }
  std::size_t bytes() const override { return sum2_.size() * 6 * sizeof(double); }
  void apply(Engine& e) override {
    if (e.time() + 0.5 * e.dt() < next_) return;
    next_ += interval_;
    const Particles& p = e.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double q[3] = {p.x[i], p.y[i], p.z[i]};
      int c[3];
      bool inside = true;
      for (int d = 0; d < 3; ++d) {
        c[d] = int(std::floor(q[d] / length_[d]));
        inside = inside && c[d] >= 0 && c[d] < cells_[d];
      }
      if (!inside) continue;
      const std::size_t k = (std::size_t(c[2]) * cells_[1] + c[1]) * cells_[0] + c[0];
      grid_.count[k] += 1.0;
      grid_.mean_vx[k] += p.vx[i];
      grid_.mean_vy[k] += p.vy[i];
      grid_.mean_vz[k] += p.vz[i];
      sum2_[k] += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    }
    ++samples_;
  }
  const FlowGrid& finish() {
    FlowGrid out = grid_;
    for (std::size_t k = 0; k < out.count.size(); ++k) {
      const double c = out.count[k];
      if (c <= 0.0) continue;
      out.mean_vx[k] /= c;
      out.mean_vy[k] /= c;
      out.mean_vz[k] /= c;
      const double mean2 = out.mean_vx[k] * out.mean_vx[k] + out.mean_vy[k] * out.mean_vy[k] +
                           out.mean_vz[k] * out.mean_vz[k];
      // Granular temperature: one third of the velocity variance about the cell's mean flow.
      out.temperature[k] = std::max(0.0, sum2_[k] / c - mean2) / 3.0;
      out.count[k] = c / std::max(1, samples_);
    }
    finished_ = out;
    return finished_;
  }

 private:
  double interval_;
  double next_ = 0.0;
  int cells_[3];
  double length_[3];
  FlowGrid grid_, finished_;
  std::vector<double> sum2_;
  int samples_ = 0;
};

}  // namespace

std::vector<std::unique_ptr<Effect>> make_granular_temperature_grid(const Scene& scene, Engine&,
                                                                    const SetupContext&) {
  std::vector<std::unique_ptr<Effect>> out;
  out.push_back(std::make_unique<GranularTemperatureGrid>(scene));
  return out;
}

const FlowGrid* flow_grid(Engine& engine) {
  auto* g = engine.find_effect<GranularTemperatureGrid>();
  return g ? &g->finish() : nullptr;
}

}  // namespace scincus::dem
