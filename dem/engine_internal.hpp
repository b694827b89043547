#pragma once
// Internal to dem/: the engine's parts shared by its files — the engine (dem/engine.cpp), the
// pair kernel (dem/pair_kernel.cpp) and the neighbour lists (dem/neighbours.cpp). Not included
// outside dem/.
#include <memory>
#include <utility>
#include <vector>

#include "dem/engine.hpp"

namespace scincus::dem {

struct Engine::PairArrays {
  // Cundall history ξ of the first grain of each listed pair (only with the cundall model).
  std::vector<double> hx, hy, hz;
  // Force on the first grain and n × F_t of each cross-block pair (threads > 1 only).
  std::vector<double> fx, fy, fz, tx, ty, tz;
  bool history = false;
  void resize_history(std::size_t pairs) {
    if (history) {
      for (auto* v : {&hx, &hy, &hz}) v->assign(pairs, 0.0);
    }
  }
  void resize_cross(std::size_t cross) {
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->resize(cross);
  }
  std::size_t bytes() const { return (hx.capacity() * 3 + fx.capacity() * 6) * sizeof(double); }
};

// Grains cut into contiguous blocks, one per thread (dem/engine.hpp, "Determinism").
struct Engine::Blocks {
  std::vector<int> start;        // block b holds grains [start[b], start[b + 1])
  std::vector<int> pair_i;       // first grain of each listed pair
  std::vector<int> row_split;    // per grain: first pair of its row whose second grain lies in a
                                 // later block (row_start[i + 1] when none)
  std::vector<int> cross_start;  // block b's cross pairs are [cross_start[b], cross_start[b + 1])
  // The listed pair of each cross slot: the cross pairs are computed in equal shares by all the
  // threads, not by their block's (with blocks split along z-major cell order, every cross pair
  // of two blocks belongs to the lower one, and its thread computed them while the other waited).
  std::vector<int> cross_pair;
  // Cross pairs by second grain: (grain, cross index), sorted; block b's are
  // [incoming_start[b], incoming_start[b + 1]).
  std::vector<std::pair<int, int>> incoming;
  std::vector<int> incoming_start;
  std::size_t count() const { return start.size() - 1; }
  std::size_t bytes() const {
    return (start.capacity() + pair_i.capacity() + row_split.capacity() + cross_start.capacity() +
            cross_pair.capacity() + incoming_start.capacity()) *
               sizeof(int) +
           incoming.capacity() * sizeof(std::pair<int, int>);
  }
};

class Engine::PairKernel {
 public:
  virtual ~PairKernel() = default;
  // finish: call Engine::finish_block for each block as soon as its pair forces are complete.
  virtual void pair_forces(Engine& e, bool finish) = 0;
};

// Restrict pointers to the grain arrays, for the hot loops: through the vectors' references the
// compiler must assume that a store to one array moves the others, which stops vectorization.
struct GrainArrays {
  double* __restrict x;
  double* __restrict y;
  double* __restrict z;
  double* __restrict vx;
  double* __restrict vy;
  double* __restrict vz;
  double* __restrict wx;
  double* __restrict wy;
  double* __restrict wz;
  double* __restrict fx;
  double* __restrict fy;
  double* __restrict fz;
  double* __restrict tx;
  double* __restrict ty;
  double* __restrict tz;
  const double* __restrict radius;
  const double* __restrict mass;
  const double* __restrict inv_mass;
  const double* __restrict inv_inertia;
  const int* __restrict species;
  explicit GrainArrays(Particles& p)
      : x(p.x.data()),
        y(p.y.data()),
        z(p.z.data()),
        vx(p.vx.data()),
        vy(p.vy.data()),
        vz(p.vz.data()),
        wx(p.wx.data()),
        wy(p.wy.data()),
        wz(p.wz.data()),
        fx(p.fx.data()),
        fy(p.fy.data()),
        fz(p.fz.data()),
        tx(p.tx.data()),
        ty(p.ty.data()),
        tz(p.tz.data()),
        radius(p.radius.data()),
        mass(p.mass.data()),
        inv_mass(p.inv_mass.data()),
        inv_inertia(p.inv_inertia.data()),
        species(p.species.data()) {}
};

// The pair kernel variant for the scene's contact law (dem/pair_kernel.cpp).
std::unique_ptr<Engine::PairKernel> make_pair_kernel(const Scene& scene);

}  // namespace scincus::dem
