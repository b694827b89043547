#pragma once
// The DEM engine: structure-of-arrays grains, cell list + Verlet list with a skin, velocity-Verlet
// translation and rotation, and the effects a scene declares, assembled once into the fixed phases
// of dem/step.hpp.
//
// Determinism: the pair forces are summed into each grain in one fixed order whatever the number
// of OpenMP threads (per grain: zero, then its pairs as the second member in ascending first index,
// then its own row in ascending second index; the order of a serial Newton's-third-law scatter).
// With T threads the grains are cut into T contiguous blocks (sorted by cell, so a block is a slab
// of the bed); pairs whose second grain lies in a later block are computed first into a small
// cross-pair array, then every block scatters its own pairs and adds the cross pairs at the
// position the serial order puts them. Results are bit-for-bit the same for any number of threads;
// the cost is that array (the pairs crossing a block boundary) and one barrier per step.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dem/contact.hpp"
#include "dem/overlap.hpp"
#include "dem/scene.hpp"
#include "dem/step.hpp"

namespace scincus::dem {

struct Particles {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<int> species;
  std::vector<std::int64_t> id;  // stable identity (the order grains were created in)

  std::size_t size() const { return x.size(); }
  // Adds a grain at rest; inertia is that of a solid sphere, 2/5 m r².
  void add(double px, double py, double pz, double r, int species_index, double density);
  // Reorders every array: element i of the result is element new_to_old[i] of the input.
  void permute(const std::vector<int>& new_to_old);
  std::size_t bytes_per_particle() const;
};

class Engine;

// What the set-up knows beyond the scene's settings, handed to every effect factory
// (dem/effect_registry.hpp, setup_context).
struct SetupContext {
  double bed_surface_z_m = 0.0;  // bed_surface_z (dem/intruders.hpp) of the grains the run starts
                                 // from, before grains are cleared for the bodies; NaN for the
                                 // effects the engine builds itself (walls, gravity)
  Vec3 gravity_m_s2;             // the declared gravity; zero without
};

// An effect: one job (a force term, a motion, a recorder) in one phase.
class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string_view name() const = 0;
  virtual Phase phase() const = 0;
  virtual void apply(Engine& engine) = 0;
  // Grains were reordered (new_to_old as in Particles::permute); per-grain state must follow.
  virtual void on_reorder(const std::vector<int>& /*new_to_old*/) {}
  virtual std::size_t bytes() const { return 0; }
  // Adds δ/r of each contact this effect resolved at its last force evaluation (a body's grain
  // contacts) to the run's overlap distribution; effects without contacts add nothing.
  virtual void add_overlaps(OverlapHistogram& /*histogram*/) const {}
};

// An effect whose work splits by grain (as LAMMPS's per-atom fixes): apply_range touches only
// grains [lo, hi) — their forces, torques and its own per-grain state. The engine then runs it on
// each thread's block inside the force region, right after that block's pair forces, which gives
// every grain the same sums in the same order as a serial run.
class GrainRangeEffect : public Effect {
 public:
  // Serial work before the ranges of a step (e.g. a near list after a neighbour build).
  virtual void prepare(Engine& /*engine*/) {}
  virtual void apply_range(Engine& engine, int lo, int hi) = 0;
  void apply(Engine& engine) final;
};

// A plane wall: points p with dot(p − point, normal) ≥ 0 are inside.
struct Wall {
  std::string name;
  Vec3 point;
  Vec3 normal;  // unit, pointing into the box
};

struct EngineOptions {
  double dt_s = 0.0;      // required
  double skin_m = 0.0;    // required
  int threads = 0;        // 0: OpenMP default
  int reorder_every = 1;  // reorder by cell every n-th neighbour build (0: never)
};

class Engine {
 public:
  // Builds the engine for a scene: pair coefficient table, kernel variant, walls, gravity and the
  // kernel-level effects (rotation, friction law, history) from the effect registry. Intruders and
  // recorders are added by the caller through add_effect (the registry's factories).
  Engine(const Scene& scene, Particles particles, const EngineOptions& options);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  void step();
  void run(std::int64_t steps);
  void add_effect(std::unique_ptr<Effect> effect);

  // The names of the assembled effects in phase order (kernel-level effects first).
  std::vector<std::string> effects() const;
  template <class F>
  void for_each_effect(F&& f) {
    for (auto& e : effects_) f(*e);
  }
  template <class T>
  T* find_effect() {
    for (auto& e : effects_) {
      if (auto* p = dynamic_cast<T*>(e.get())) return p;
    }
    return nullptr;
  }

  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  const Scene& scene() const { return scene_; }
  const std::vector<Wall>& walls() const { return walls_; }
  double dt() const { return options_.dt_s; }
  double time() const { return time_s_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t neighbour_builds() const { return builds_; }
  std::size_t listed_pairs() const { return pair_j_.size(); }
  double skin() const { return options_.skin_m; }
  bool rotation() const { return scene_.contact.rotation; }
  const PairCoefficients& coefficients(int si, int sj) const {
    return pair_table_[std::size_t(si) * species_count_ + std::size_t(sj)];
  }
  const PairCoefficients& wall_coefficients(int si) const { return wall_table_[si]; }

  // Diagnostics, computed serially from the current state (deterministic).
  double kinetic_energy() const;           // translation + rotation, J
  double elastic_energy() const;           // Σ 2/5 k δ^{5/2} (Hertz) or 1/2 k δ² (linear)
  double gravitational_energy() const;     // −Σ m g·x (0 without gravity)
  double max_overlap_over_radius() const;  // over grain pairs and walls
  // δ/r of every touching grain pair, grain–wall contact and (through Effect::add_overlaps) body
  // contact of the current state, added to `histogram`.
  void add_overlaps(OverlapHistogram& histogram) const;
  int contacts() const;                    // grain pairs overlapping (δ > 0)
  Vec3 wall_normal_force(int wall) const;  // elastic + damping normal force of one wall
  std::size_t memory_bytes() const;

  // Forces the next step to rebuild (after positions were edited from outside).
  void invalidate_neighbours() { force_rebuild_ = true; }
  // Sets forces (and torques) for the current positions and velocities (also done at start).
  void compute_forces();

  // Internals shared with the pair kernel and the neighbour lists (dem/engine_internal.hpp).
  struct PairArrays;
  class PairKernel;
  struct Blocks;
  PairArrays& pairs() { return *pairs_; }
  const Blocks& blocks() const { return *blocks_; }
  const std::vector<int>& row_start() const { return row_start_; }
  const std::vector<int>& pair_j() const { return pair_j_; }
  // Called by the pair kernel for each block once its pair forces are complete (inside the
  // force region when threads > 1): the fused wall effects, then the fused closing kick.
  void finish_block(int lo, int hi);

 private:
  void build_neighbours();
  void build_blocks();
  void run_phase(Phase phase);
  void kick_drift();
  template <bool kRotation>
  void kick_drift_with();
  void kick();
  void kick_range(int lo, int hi);
  template <bool kGravity, bool kRotation>
  void kick_with(int lo, int hi);
  static std::pair<int, int> thread_range(int n);
  std::pair<int, int> block_range(int n) const;
  void plan_force_region();
  void check_safety();

  Scene scene_;
  Particles p_;
  EngineOptions options_;
  std::size_t species_count_ = 0;
  std::vector<PairCoefficients> pair_table_;
  std::vector<PairCoefficients> wall_table_;
  std::vector<Wall> walls_;
  std::vector<std::string> kernel_effects_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<std::vector<Effect*>> phase_effects_;
  const Effect* gravity_effect_ = nullptr;  // applied inside kick() during step()
  Vec3 gravity_m_s2_;                       // what the closing kick adds (SetupContext)
  // What step() runs inside the force region (plan_force_region): the wall effects when each is
  // a GrainRangeEffect and nothing runs between the pair forces and them, and the closing kick
  // when nothing serial runs between the walls and it either.
  std::vector<GrainRangeEffect*> fused_walls_;
  bool fused_kick_ = false;

  // Neighbour list: half list in CSR form (row i holds j > i, ascending).
  std::vector<int> row_start_, pair_j_;
  // Per row, the listed pairs already touching at the build: the expensive ones, which the block
  // boundaries balance (build_blocks).
  std::vector<int> row_touching_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<int> cell_of_, cell_start_, cell_order_;
  double cell_size_ = 0.0;
  int cells_[3] = {1, 1, 1};
  double max_displacement2_ = 0.0;
  bool force_rebuild_ = true;
  std::int64_t builds_ = 0;
  std::unique_ptr<PairArrays> pairs_;
  std::unique_ptr<Blocks> blocks_;

  std::unique_ptr<PairKernel> kernel_;
  int threads_ = 1;
  bool forces_valid_ = false;

  double time_s_ = 0.0;
  std::int64_t steps_ = 0;
  double ke_reference_ = 0.0;

 public:
  int threads() const { return threads_; }
};

// Thrown when a run produces NaN or its kinetic energy blows up; the caller writes a checkpoint.
class BlowUp : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace scincus::dem
