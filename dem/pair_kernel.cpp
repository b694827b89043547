// The pair kernel: the contact forces of every listed grain pair, summed into the grains in the
// fixed order of dem/engine.hpp ("Determinism"), in chunks that vectorize (docs/dem.md,
// "Performance").
#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>

#include "dem/contact_law.hpp"
#include "dem/engine.hpp"
#include "dem/engine_internal.hpp"

namespace scincus::dem {
namespace {

// The pair kernel's loops are compiled twice, for AVX2 and for the baseline, and the processor's
// picks one when the program loads (GCC function multiversioning). Not under the sanitizers,
// whose instrumentation and ifunc resolvers do not mix.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(SCINCUS_SANITIZED)
#define SCINCUS_DEM_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SCINCUS_DEM_SIMD_CLONES
#endif

// The pair loop. One instance per step holds the raw arrays; contact() is the whole contact
// computation of one listed pair, shared by both phases so that they give the same bits. The
// per-pair functions are always inlined into the cloned loops: left to the heuristics, GCC kept
// contact() out of line for one variant (Hertz + Coulomb + rotation) once the kernel had a file of
// its own, and the chunk loop did not vectorize (1.7 x slower).
template <class Normal, class Tangential, bool kRotation>
class PairLoop {
 public:
  static constexpr bool kTorque = kRotation && !std::is_same_v<Tangential, NoFriction>;
  static constexpr bool kHistory = std::is_same_v<Tangential, CundallHistory>;
  static constexpr int kChunk = 128;
  // Rows of a chunk's results: force on the first grain, n × F_t, and the new Cundall history.
  static constexpr int kOut = kHistory ? 9 : 6;

  explicit PairLoop(Engine& e)
      : g_(e.particles()),
        row_start_(e.row_start().data()),
        pair_j_(e.pair_j().data()),
        table_(&e.coefficients(0, 0)),
        species_(int(e.scene().species.size())),
        dt_(e.dt()),
        kt_ratio_(e.scene().contact.tangential_stiffness_ratio),
        pa_(e.pairs()),
        blocks_(e.blocks()) {}

  // Whether listed pair (i, j) overlaps (NaN positions count as touching, so they propagate to
  // the blow-up check). Without contact a Cundall history is reset.
  [[gnu::always_inline]] inline bool touching(int j, int k, double xi, double yi, double zi,
                                              double ri) {
    const double dx = g_.x[j] - xi, dy = g_.y[j] - yi, dz = g_.z[j] - zi;
    const double rs = ri + g_.radius[j];
    const bool touch = !(dx * dx + dy * dy + dz * dz >= rs * rs);
    if constexpr (kHistory) {
      // Selected, not branched: the contact test is unpredictable in a dense bed.
      pa_.hx[k] = select(touch, pa_.hx[k], 0.0);
      pa_.hy[k] = select(touch, pa_.hy[k], 0.0);
      pa_.hz[k] = select(touch, pa_.hz[k], 0.0);
    }
    return touch;
  }

  // Force on i (f), n × F_t (t) and the new Cundall history (h) of the touching listed pair
  // k = (i, j); the history is read here and written back by the caller (no scatter in the
  // vectorized loop).
  [[gnu::always_inline]] inline void contact(int i, int j, int k, double xi, double yi, double zi,
                                             double ri, Vec3& f, Vec3& t, Vec3& h) {
    const double dx = g_.x[j] - xi, dy = g_.y[j] - yi, dz = g_.z[j] - zi;
    const double rj = g_.radius[j];
    const double d = root(dx * dx + dy * dy + dz * dz);
    const double inv_d = 1.0 / d;
    const Vec3 nrm{dx * inv_d, dy * inv_d, dz * inv_d};
    Vec3 v_rel{g_.vx[j] - g_.vx[i], g_.vy[j] - g_.vy[i], g_.vz[j] - g_.vz[i]};
    if constexpr (kRotation) {
      const Vec3 w{ri * g_.wx[i] + rj * g_.wx[j], ri * g_.wy[i] + rj * g_.wy[j],
                   ri * g_.wz[i] + rj * g_.wz[j]};
      v_rel = v_rel - cross(w, nrm);
    }
    const PairCoefficients& c = table_[g_.species[i] * species_ + g_.species[j]];
    if constexpr (kHistory) h = {pa_.hx[k], pa_.hy[k], pa_.hz[k]};
    contact_force<Normal, Tangential, kRotation>(
        nrm, ri + rj - d, v_rel, c, g_.inv_mass[i] + g_.inv_mass[j], dt_, kt_ratio_, &h, f, t);
  }

  // The contacts of a chunk, all touching: touch[q] is a listed pair, its force on the first
  // grain and n × F_t go to column q of out. A straight loop without branches, gathers only, so
  // that it vectorizes (each contact's bits do not depend on the lane it runs in: dem/ is compiled
  // without FP contraction).
  // Inlined into its (cloned) callers so that it is compiled for their instruction set; it works
  // on a local copy of the loop so that the array pointers are known not to change while out is
  // written (the compiler keeps them in registers, which is what lets the loop vectorize).
  [[gnu::always_inline]] inline void touching_contacts(int m, const int* __restrict touch,
                                                       double (&out)[kOut][kChunk]) {
    PairLoop self = *this;
    const int* __restrict pair_i = blocks_.pair_i.data();
    for (int q = 0; q < m; ++q) {
      const int k = touch[q];
      const int i = pair_i[k], j = self.pair_j_[k];
      Vec3 f, t, h;
      self.contact(i, j, k, self.g_.x[i], self.g_.y[i], self.g_.z[i], self.g_.radius[i], f, t, h);
      out[0][q] = f.x;
      out[1][q] = f.y;
      out[2][q] = f.z;
      if constexpr (kTorque) {
        out[3][q] = t.x;
        out[4][q] = t.y;
        out[5][q] = t.z;
      }
      if constexpr (kHistory) {
        out[6][q] = h.x;
        out[7][q] = h.y;
        out[8][q] = h.z;
      }
    }
    if constexpr (kHistory) {
      for (int q = 0; q < m; ++q) {
        const auto k = std::size_t(touch[q]);
        pa_.hx[k] = out[6][q];
        pa_.hy[k] = out[7][q];
        pa_.hz[k] = out[8][q];
      }
    }
  }

  // Lists the touching pairs among [k0, k1) (their pair index into touch, and position into
  // slot) without a branch: a dense bed lists ≈ 40 % non-touching pairs within the skin.
  // Only pairs with k < limit[first grain] count (the in-block part of each row).
  [[gnu::always_inline]] inline int list_touching(int k0, int k1, const int* __restrict limit,
                                                  int* __restrict touch) {
    const int* __restrict pair_i = blocks_.pair_i.data();
    int m = 0;
    for (int k = k0; k < k1; ++k) {
      const int i = pair_i[k];
      touch[m] = k;
      m += touching(pair_j_[k], k, g_.x[i], g_.y[i], g_.z[i], g_.radius[i]) & (k < limit[i]);
    }
    return m;
  }

  // Phase 1: the cross slots [c0, c1) into the cross arrays (zero where not touching). Each slot
  // is one listed pair, computed alone, so which thread computes it changes no bit.
  SCINCUS_DEM_SIMD_CLONES void cross_pairs(std::size_t c0, std::size_t c1) {
    for (auto* v : {&pa_.fx, &pa_.fy, &pa_.fz, &pa_.tx, &pa_.ty, &pa_.tz}) {
      if (!kTorque && v == &pa_.tx) break;
      std::fill(v->begin() + std::ptrdiff_t(c0), v->begin() + std::ptrdiff_t(c1), 0.0);
    }
    const int* __restrict pair_i = blocks_.pair_i.data();
    const int* __restrict cross_pair = blocks_.cross_pair.data();
    int touch[kChunk] = {};  // initialized: GCC cannot see that only [0, m) is read
    int slot[kChunk];
    int m = 0;
    for (int c = int(c0); c < int(c1); ++c) {
      const int k = cross_pair[c], i = pair_i[k];
      touch[m] = k;
      slot[m] = c;
      m += touching(pair_j_[k], k, g_.x[i], g_.y[i], g_.z[i], g_.radius[i]);
      if (m == kChunk) m = store_cross(m, touch, slot);
    }
    store_cross(m, touch, slot);
  }

  // Computes m touching cross pairs and stores each at its slot of the cross arrays; returns 0.
  [[gnu::always_inline]] inline int store_cross(int m, const int* touch, const int* slot) {
    alignas(64) double out[kOut][kChunk];
    touching_contacts(m, touch, out);
    for (int q = 0; q < m; ++q) {
      const auto c = std::size_t(slot[q]);
      pa_.fx[c] = out[0][q];
      pa_.fy[c] = out[1][q];
      pa_.fz[c] = out[2][q];
      if constexpr (kTorque) {
        pa_.tx[c] = out[3][q];
        pa_.ty[c] = out[4][q];
        pa_.tz[c] = out[5][q];
      }
    }
    return 0;
  }

  // Phase 2 of block b: every grain of the block gets its total pair force and torque, summed in
  // the serial scatter order (incoming cross pairs, then in-block pairs in row order).
  SCINCUS_DEM_SIMD_CLONES void block_forces(std::size_t b) {
    const int lo = blocks_.start[b], hi = blocks_.start[b + 1];
    const int* split = blocks_.row_split.data();
    for (int i = lo; i < hi; ++i) {
      g_.fx[i] = g_.fy[i] = g_.fz[i] = 0.0;
      if constexpr (kRotation) g_.tx[i] = g_.ty[i] = g_.tz[i] = 0.0;
    }
    for (int q = blocks_.incoming_start[b]; q < blocks_.incoming_start[b + 1]; ++q) {
      const auto [j, c] = blocks_.incoming[std::size_t(q)];
      g_.fx[j] -= pa_.fx[std::size_t(c)];
      g_.fy[j] -= pa_.fy[std::size_t(c)];
      g_.fz[j] -= pa_.fz[std::size_t(c)];
      if constexpr (kTorque) {
        g_.tx[j] += pa_.tx[std::size_t(c)];
        g_.ty[j] += pa_.ty[std::size_t(c)];
        g_.tz[j] += pa_.tz[std::size_t(c)];
      }
    }
    // The block's pairs as one flat range, in chunks: the touching in-block pairs are listed,
    // computed together, then summed straight into the grains' arrays in ascending pair order,
    // which is the serial order for every grain.
    const int* pair_i = blocks_.pair_i.data();
    const int kb = row_start_[lo], ke = row_start_[hi];
    int touch[kChunk] = {};  // initialized: GCC cannot see that only [0, m) is read
    alignas(64) double out[kOut][kChunk];
    for (int k0 = kb; k0 < ke; k0 += kChunk) {
      const int m = list_touching(k0, std::min(ke, k0 + kChunk), split, touch);
      touching_contacts(m, touch, out);
      for (int q = 0; q < m; ++q) {
        const int k = touch[q];
        const int i = pair_i[k], j = pair_j_[k];
        g_.fx[i] += out[0][q];
        g_.fy[i] += out[1][q];
        g_.fz[i] += out[2][q];
        g_.fx[j] -= out[0][q];
        g_.fy[j] -= out[1][q];
        g_.fz[j] -= out[2][q];
        if constexpr (kTorque) {
          g_.tx[i] += out[3][q];
          g_.ty[i] += out[4][q];
          g_.tz[i] += out[5][q];
          g_.tx[j] += out[3][q];
          g_.ty[j] += out[4][q];
          g_.tz[j] += out[5][q];
        }
      }
    }
    // Each row's cross pairs come last in its row; no later in-block pair touches grain i again.
    int c = blocks_.cross_start[b];
    for (int i = lo; i < hi; ++i) {
      for (int k = split[i]; k < row_start_[i + 1]; ++k, ++c) {
        g_.fx[i] += pa_.fx[std::size_t(c)];
        g_.fy[i] += pa_.fy[std::size_t(c)];
        g_.fz[i] += pa_.fz[std::size_t(c)];
        if constexpr (kTorque) {
          g_.tx[i] += pa_.tx[std::size_t(c)];
          g_.ty[i] += pa_.ty[std::size_t(c)];
          g_.tz[i] += pa_.tz[std::size_t(c)];
        }
      }
      if constexpr (kRotation) {
        const double ri = g_.radius[i];
        g_.tx[i] *= ri;
        g_.ty[i] *= ri;
        g_.tz[i] *= ri;
      }
    }
  }

 private:
  GrainArrays g_;
  const int* __restrict row_start_;
  const int* __restrict pair_j_;
  const PairCoefficients* __restrict table_;
  int species_;
  double dt_;
  double kt_ratio_;
  Engine::PairArrays& pa_;
  const Engine::Blocks& blocks_;
};

template <class Normal, class Tangential, bool kRotation>
class PairKernelImpl final : public Engine::PairKernel {
 public:
  void pair_forces(Engine& e, bool finish) override {
    PairLoop<Normal, Tangential, kRotation> loop(e);
    const Engine::Blocks& blocks = e.blocks();
    const int count = int(blocks.count());
    if (count == 1) {  // serial: no cross pairs, no OpenMP region
      loop.block_forces(0);
      if (finish) e.finish_block(0, int(e.particles().size()));
      return;
    }
    // One region: the cross pairs in equal shares, a barrier, then each block's own sums and
    // what the engine fused after them (block b is thread b's with schedule(static, 1)).
    const std::size_t cross = blocks.cross_pair.size();
#pragma omp parallel num_threads(e.threads())
    {
#pragma omp for schedule(static, 1)
      for (int b = 0; b < count; ++b)
        loop.cross_pairs(cross * std::size_t(b) / std::size_t(count),
                         cross * std::size_t(b + 1) / std::size_t(count));
#pragma omp for schedule(static, 1) nowait
      for (int b = 0; b < count; ++b) {
        loop.block_forces(std::size_t(b));
        if (finish) e.finish_block(blocks.start[std::size_t(b)], blocks.start[std::size_t(b) + 1]);
      }
    }
  }
};

}  // namespace

std::unique_ptr<Engine::PairKernel> make_pair_kernel(const Scene& scene) {
  std::unique_ptr<Engine::PairKernel> kernel;
  dispatch_contact_model(
      scene.contact.normal, scene.contact.tangential, scene.contact.rotation,
      [&]<class N, class T, bool R>() { kernel = std::make_unique<PairKernelImpl<N, T, R>>(); });
  return kernel;
}

}  // namespace scincus::dem
