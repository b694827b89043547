#include "dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string_view>
#include <tuple>

#include "core/units.hpp"
#include "dem/contact_law.hpp"
#include "dem/effect_registry.hpp"
#include "dem/engine_internal.hpp"

namespace scincus::dem {

// ---------------------------------------------------------------------------------------------
// Particles

void Particles::add(double px, double py, double pz, double r, int species_index, double density) {
  const double m = density * 4.0 / 3.0 * core::kPi * r * r * r;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) {
    v->push_back(0.0);
  }
  x.back() = px;
  y.back() = py;
  z.back() = pz;
  radius.push_back(r);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * r * r));
  species.push_back(species_index);
  id.push_back(std::int64_t(id.size()));
}

namespace {
template <class T>
void permute_vector(std::vector<T>& v, const std::vector<int>& new_to_old,
                    std::vector<T>& scratch) {
  scratch.resize(new_to_old.size());
  for (std::size_t i = 0; i < new_to_old.size(); ++i) scratch[i] = v[std::size_t(new_to_old[i])];
  v.swap(scratch);
}
}  // namespace

void Particles::permute(const std::vector<int>& new_to_old) {
  std::vector<double> scratch;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius,
                  &mass, &inv_mass, &inv_inertia}) {
    permute_vector(*v, new_to_old, scratch);
  }
  std::vector<int> scratch_int;
  permute_vector(species, new_to_old, scratch_int);
  std::vector<std::int64_t> scratch_id;
  permute_vector(id, new_to_old, scratch_id);
}

std::size_t Particles::bytes_per_particle() const {
  return 19 * sizeof(double) + sizeof(int) + sizeof(std::int64_t);
}

// ---------------------------------------------------------------------------------------------
// Engine

Engine::Engine(const Scene& scene, Particles particles, const EngineOptions& options)
    : scene_(scene), p_(std::move(particles)), options_(options) {
  if (!(options_.dt_s > 0.0) || !(options_.skin_m > 0.0)) {
    throw std::invalid_argument("Engine: dt and skin must be positive");
  }
  threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
  species_count_ = scene_.species.size();
  pair_table_.resize(species_count_ * species_count_);
  wall_table_.resize(species_count_);
  // Mixing rule for unlike species: arithmetic means of k, G_n and μ (the papers' beds use one
  // material, so like pairs are what matters; stated in docs/dem.md).
  for (std::size_t a = 0; a < species_count_; ++a) {
    const auto& sa = scene_.species[a];
    for (std::size_t b = 0; b < species_count_; ++b) {
      const auto& sb = scene_.species[b];
      pair_table_[a * species_count_ + b] = {0.5 * (sa.k + sb.k), 0.5 * (sa.g_n + sb.g_n),
                                             0.5 * (sa.mu + sb.mu)};
    }
    wall_table_[a] = {sa.k, sa.g_n, scene_.container.wall_mu};
  }
  const auto& box = scene_.container.size_m;
  const auto& c = scene_.container;
  if (c.floor) walls_.push_back({"floor", {0, 0, 0}, {0, 0, 1}});
  if (c.ceiling) walls_.push_back({"ceiling", {0, 0, box[2]}, {0, 0, -1}});
  if (c.walls_x) {
    walls_.push_back({"wall_x_low", {0, 0, 0}, {1, 0, 0}});
    walls_.push_back({"wall_x_high", {box[0], 0, 0}, {-1, 0, 0}});
  }
  if (c.walls_y) {
    walls_.push_back({"wall_y_low", {0, 0, 0}, {0, 1, 0}});
    walls_.push_back({"wall_y_high", {0, box[1], 0}, {0, -1, 0}});
  }
  pairs_ = std::make_unique<PairArrays>();
  blocks_ = std::make_unique<Blocks>();
  pairs_->history = scene_.contact.tangential == TangentialModel::cundall;
  kernel_ = make_pair_kernel(scene_);
  phase_effects_.resize(kPhaseCount);
  // The bed surface is the run's (assemble_run_effects): the effects built here do not use it.
  const SetupContext setup = setup_context(scene_, std::numeric_limits<double>::quiet_NaN());
  gravity_m_s2_ = setup.gravity_m_s2;
  // Kernel-level effects are reported, the force/motion effects are assembled from the registry.
  for (const EffectRow& row : effect_registry()) {
    if (!row.declared(scene_)) continue;
    if (row.kind == EffectKind::kernel) {
      kernel_effects_.push_back(row.name);
    } else if (row.make && row.assembled_by_engine) {
      for (auto& effect : row.make(scene_, *this, setup)) {
        // Gravity stays a listed body force (and is applied by compute_forces), but in step() it
        // is added inside the closing kick: one pass over the grains instead of two.
        if (row.in_closing_kick) gravity_effect_ = effect.get();
        add_effect(std::move(effect));
      }
    }
  }
}

Engine::~Engine() = default;

void GrainRangeEffect::apply(Engine& engine) {
  prepare(engine);
  apply_range(engine, 0, int(engine.particles().size()));
}

void Engine::add_effect(std::unique_ptr<Effect> effect) {
  phase_effects_[int(effect->phase())].push_back(effect.get());
  effects_.push_back(std::move(effect));
  forces_valid_ = false;  // the next step recomputes the forces and re-plans the force region
}

std::vector<std::string> Engine::effects() const {
  std::vector<std::string> names = kernel_effects_;
  for (int ph = 0; ph < kPhaseCount; ++ph) {
    for (const Effect* e : phase_effects_[ph]) names.emplace_back(e->name());
  }
  return names;
}

void Engine::run_phase(Phase phase) {
  for (Effect* e : phase_effects_[int(phase)]) e->apply(*this);
}

void Engine::compute_forces() {
  const double max_allowed = 0.25 * options_.skin_m * options_.skin_m;
  if (force_rebuild_ || max_displacement2_ > max_allowed) build_neighbours();
  run_phase(Phase::neighbours);
  kernel_->pair_forces(*this, false);
  run_phase(Phase::wall_forces);
  run_phase(Phase::body_forces);
  run_phase(Phase::intruder_forces);
  forces_valid_ = true;
}

void Engine::plan_force_region() {
  fused_walls_.clear();
  fused_kick_ = false;
  if (!phase_effects_[int(Phase::pair_forces)].empty()) return;
  for (Effect* e : phase_effects_[int(Phase::wall_forces)]) {
    auto* ranged = dynamic_cast<GrainRangeEffect*>(e);
    if (ranged == nullptr) {
      fused_walls_.clear();
      return;
    }
    fused_walls_.push_back(ranged);
  }
  const auto& body = phase_effects_[int(Phase::body_forces)];
  const bool only_gravity =
      std::all_of(body.begin(), body.end(), [&](const Effect* e) { return e == gravity_effect_; });
  fused_kick_ = only_gravity && phase_effects_[int(Phase::intruder_forces)].empty();
}

void Engine::finish_block(int lo, int hi) {
  for (GrainRangeEffect* e : fused_walls_) e->apply_range(*this, lo, hi);
  if (fused_kick_) kick_range(lo, hi);
}

void Engine::step() {
  if (!forces_valid_) {
    run_phase(Phase::intruder_motion);
    compute_forces();
    plan_force_region();
    ke_reference_ = kinetic_energy();
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double v = scene_.run.expected_speed_m_s;
      ke_reference_ += 0.5 * p_.mass[i] * v * v;
    }
  }
  kick_drift();
  run_phase(Phase::kick_drift);
  time_s_ += options_.dt_s;
  ++steps_;
  const double max_allowed = 0.25 * options_.skin_m * options_.skin_m;
  if (force_rebuild_ || max_displacement2_ > max_allowed) build_neighbours();
  run_phase(Phase::neighbours);
  run_phase(Phase::intruder_motion);
  for (GrainRangeEffect* e : fused_walls_) e->prepare(*this);
  // The force region: pair forces, then per block the fused walls and kick (plan_force_region).
  kernel_->pair_forces(*this, !fused_walls_.empty() || fused_kick_);
  run_phase(Phase::pair_forces);
  if (fused_walls_.empty()) run_phase(Phase::wall_forces);
  for (Effect* e : phase_effects_[int(Phase::body_forces)]) {
    if (e != gravity_effect_) e->apply(*this);
  }
  run_phase(Phase::intruder_forces);
  if (!fused_kick_) kick();  // adds gravity (fused) before the half kick
  run_phase(Phase::kick);
  run_phase(Phase::intruder_dynamics);
  run_phase(Phase::record);
  if (steps_ % 100 == 0) check_safety();
  run_phase(Phase::safety);
}

void Engine::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

// The integrator loops stream every grain array once; through GrainArrays and with the rotation
// switch as a template parameter they vectorize.
namespace {
// v += h · F/m, ω += h · T/I (rotation) for grains [lo, hi).
template <bool kRotation>
inline void half_kick(const GrainArrays& a, int lo, int hi, double h) {
  for (int i = lo; i < hi; ++i) {
    const double s = h * a.inv_mass[i];
    a.vx[i] += s * a.fx[i];
    a.vy[i] += s * a.fy[i];
    a.vz[i] += s * a.fz[i];
    if constexpr (kRotation) {
      const double b = h * a.inv_inertia[i];
      a.wx[i] += b * a.tx[i];
      a.wy[i] += b * a.ty[i];
      a.wz[i] += b * a.tz[i];
    }
  }
}
}  // namespace

void Engine::kick_drift() {
  if (scene_.contact.rotation) {
    kick_drift_with<true>();
  } else {
    kick_drift_with<false>();
  }
}

// The opening half kick and the drift; the largest squared displacement since the last
// neighbour build is reduced over threads (max is exact, so the result is thread-independent).
template <bool kRotation>
void Engine::kick_drift_with() {
  const int n = int(p_.size());
  const double h = 0.5 * options_.dt_s;
  const double dt = options_.dt_s;
  const GrainArrays a(p_);
  const double* __restrict x0 = x0_.data();
  const double* __restrict y0 = y0_.data();
  const double* __restrict z0 = z0_.data();
  double max_d2 = 0.0;
#pragma omp parallel num_threads(threads_) reduction(max : max_d2)
  {
    const auto [lo, hi] = block_range(n);
    half_kick<kRotation>(a, lo, hi, h);
    double largest = 0.0;
    for (int i = lo; i < hi; ++i) {
      a.x[i] += dt * a.vx[i];
      a.y[i] += dt * a.vy[i];
      a.z[i] += dt * a.vz[i];
      const double dx = a.x[i] - x0[i], dy = a.y[i] - y0[i], dz = a.z[i] - z0[i];
      const double d2 = dx * dx + dy * dy + dz * dz;
      largest = std::max(largest, d2);
    }
    max_d2 = largest;
  }
  max_displacement2_ = max_d2;
}

void Engine::kick() {
#pragma omp parallel num_threads(threads_)
  {
    const auto [lo, hi] = block_range(int(p_.size()));
    kick_range(lo, hi);
  }
}

void Engine::kick_range(int lo, int hi) {
  const bool gravity = gravity_effect_ != nullptr;
  const bool rot = scene_.contact.rotation;
  if (gravity && rot) kick_with<true, true>(lo, hi);
  if (gravity && !rot) kick_with<true, false>(lo, hi);
  if (!gravity && rot) kick_with<false, true>(lo, hi);
  if (!gravity && !rot) kick_with<false, false>(lo, hi);
}

// The closing half kick of grains [lo, hi), with gravity folded in: F += m g (the same sum, in
// the same place per grain, as the Gravity effect would make) then v += dt/2 · F/m. Without
// gravity F is untouched.
template <bool kGravity, bool kRotation>
void Engine::kick_with(int lo, int hi) {
  const GrainArrays a(p_);
  if constexpr (kGravity) {
    const double gx = gravity_m_s2_.x, gy = gravity_m_s2_.y, gz = gravity_m_s2_.z;
    for (int i = lo; i < hi; ++i) {
      a.fx[i] += a.mass[i] * gx;
      a.fy[i] += a.mass[i] * gy;
      a.fz[i] += a.mass[i] * gz;
    }
  }
  half_kick<kRotation>(a, lo, hi, 0.5 * options_.dt_s);
}

// This thread's block of the pair kernel (dem/engine_internal.hpp) inside a parallel region, so
// that the grains whose forces a thread summed are the ones it moves (their cache lines stay on
// its core); the schedule(static) split where the blocks are not one per thread.
std::pair<int, int> Engine::block_range(int n) const {
  const int t = omp_get_thread_num(), count = omp_get_num_threads();
  if (int(blocks_->count()) != count || blocks_->start.back() != n) return thread_range(n);
  return {blocks_->start[std::size_t(t)], blocks_->start[std::size_t(t) + 1]};
}

// This thread's contiguous share of [0, n) inside a parallel region (the schedule(static) split).
std::pair<int, int> Engine::thread_range(int n) {
  const int t = omp_get_thread_num(), count = omp_get_num_threads();
  const int base = n / count, extra = n % count;
  const int lo = t * base + std::min(t, extra);
  return {lo, lo + base + (t < extra ? 1 : 0)};
}

void Engine::check_safety() {
  const double ke = kinetic_energy();
  if (!std::isfinite(ke)) {
    throw BlowUp("the kinetic energy is not finite (NaN) at step " + std::to_string(steps_));
  }
  if (ke > scene_.run.ke_blowup_factor * ke_reference_ && ke_reference_ > 0.0) {
    throw BlowUp("the kinetic energy blew up at step " + std::to_string(steps_) + " (" +
                 std::to_string(ke) + " J, more than " +
                 std::to_string(scene_.run.ke_blowup_factor) +
                 " x the energy of all grains at the expected speed)");
  }
}

double Engine::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e += 0.5 * p_.mass[i] * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i] + p_.vz[i] * p_.vz[i]);
    if (scene_.contact.rotation) {
      e += 0.5 / p_.inv_inertia[i] *
           (p_.wx[i] * p_.wx[i] + p_.wy[i] * p_.wy[i] + p_.wz[i] * p_.wz[i]);
    }
  }
  return e;
}

namespace {
double elastic(NormalModel model, double k, double delta) {
  return model == NormalModel::hertz ? 0.4 * k * delta * delta * std::sqrt(delta)
                                     : 0.5 * k * delta * delta;
}
}  // namespace

double Engine::elastic_energy() const {
  double e = 0.0;
  const int n = int(p_.size());
  for (int i = 0; i < n && !row_start_.empty(); ++i) {
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      const int j = pair_j_[k];
      const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i], dz = p_.z[j] - p_.z[i];
      const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta > 0.0)
        e += elastic(scene_.contact.normal, coefficients(p_.species[i], p_.species[j]).k, delta);
    }
  }
  for (const Wall& w : walls_) {
    for (int i = 0; i < n; ++i) {
      const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
      const double delta = p_.radius[i] - dist;
      if (delta > 0.0) e += elastic(scene_.contact.normal, wall_table_[p_.species[i]].k, delta);
    }
  }
  return e;
}

namespace {

// Visits every pair of the half neighbour list (CSR rows) with its squared centre distance; for
// the diagnostics outside the step (the step's kernel has its own chunked loop).
template <class Visit>
void for_each_listed_pair(const Particles& p, const std::vector<int>& row_start,
                          const std::vector<int>& pair_j, Visit&& visit) {
  if (row_start.empty()) return;
  for (int i = 0; i < int(p.size()); ++i) {
    for (int k = row_start[i]; k < row_start[i + 1]; ++k) {
      const int j = pair_j[k];
      const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
      visit(i, j, dx * dx + dy * dy + dz * dz);
    }
  }
}

}  // namespace

double Engine::gravitational_energy() const {
  if (!scene_.gravity) return 0.0;
  const auto& g = scene_.gravity->acceleration_m_s2;
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    e -= p_.mass[i] * (g[0] * p_.x[i] + g[1] * p_.y[i] + g[2] * p_.z[i]);
  }
  return e;
}

double Engine::max_overlap_over_radius() const {
  double worst = 0.0;
  const int n = int(p_.size());
  for_each_listed_pair(p_, row_start_, pair_j_, [&](int i, int j, double distance2) {
    const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(distance2);
    if (delta > 0.0) worst = std::max(worst, delta / std::min(p_.radius[i], p_.radius[j]));
  });
  for (const Wall& w : walls_) {
    for (int i = 0; i < n; ++i) {
      const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
      worst = std::max(worst, (p_.radius[i] - dist) / p_.radius[i]);
    }
  }
  return worst;
}

void Engine::add_overlaps(OverlapHistogram& histogram) const {
  for_each_listed_pair(p_, row_start_, pair_j_, [&](int i, int j, double distance2) {
    const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(distance2);
    if (delta > 0.0) histogram.add(delta / std::min(p_.radius[i], p_.radius[j]));
  });
  for (const Wall& w : walls_) {
    for (std::size_t i = 0; i < p_.size(); ++i) {
      const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
      histogram.add((p_.radius[i] - dist) / p_.radius[i]);
    }
  }
  for (const auto& e : effects_) e->add_overlaps(histogram);
}

int Engine::contacts() const {
  int count = 0;
  for_each_listed_pair(p_, row_start_, pair_j_, [&](int i, int j, double distance2) {
    const double rs = p_.radius[i] + p_.radius[j];
    count += distance2 < rs * rs;
  });
  return count;
}

Vec3 Engine::wall_normal_force(int wall) const {
  const Wall& w = walls_.at(std::size_t(wall));
  Vec3 total;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
    const double delta = p_.radius[i] - dist;
    if (delta <= 0.0) continue;
    const PairCoefficients& c = wall_table_[p_.species[i]];
    // Separation rate of grain and wall: the grain moving along the inward normal separates.
    const double v_n = dot(Vec3{p_.vx[i], p_.vy[i], p_.vz[i]}, w.normal);
    const double f = scene_.contact.normal == NormalModel::hertz
                         ? hertz_normal(delta, v_n, c.k, c.g_n)
                         : linear_normal(delta, v_n, c.k, c.g_n);
    total = total + (-f) * w.normal;  // force on the wall (pushed outwards)
  }
  return total;
}

std::size_t Engine::memory_bytes() const {
  std::size_t bytes = p_.size() * p_.bytes_per_particle();
  bytes += (row_start_.capacity() + pair_j_.capacity() + cell_of_.capacity() +
            cell_order_.capacity() + cell_start_.capacity()) *
           sizeof(int);
  bytes += (x0_.capacity() * 3) * sizeof(double);
  bytes += pairs_->bytes() + blocks_->bytes();
  for (const auto& e : effects_) bytes += e->bytes();
  return bytes;
}

}  // namespace scincus::dem
