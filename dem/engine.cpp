#include "dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "core/units.hpp"
#include "dem/contact_law.hpp"
#include "dem/effect_registry.hpp"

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
// Pair arrays and kernel variants

struct Engine::PairArrays {
  // Force on the first grain of each listed pair and n × F_t (zero when not in contact).
  std::vector<double> fx, fy, fz, tx, ty, tz;
  // Cundall history ξ of the first grain (only with the cundall model).
  std::vector<double> hx, hy, hz;
  bool history = false;
  void resize(std::size_t n) {
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->assign(n, 0.0);
    if (history) {
      for (auto* v : {&hx, &hy, &hz}) v->assign(n, 0.0);
    }
  }
  std::size_t bytes() const { return (fx.capacity() * 6 + hx.capacity() * 3) * sizeof(double); }
};

class Engine::PairKernel {
 public:
  virtual ~PairKernel() = default;
  virtual void pair_forces(Engine& e) = 0;
};

namespace {

template <class Normal, class Tangential, bool kRotation>
class PairKernelImpl final : public Engine::PairKernel {
 public:
  void pair_forces(Engine& e) override {
    Particles& p = e.particles();
    Engine::PairArrays& pa = e.pairs();
    const auto& row_start = e.row_start();
    const auto& pair_j = e.pair_j();
    const int n = int(p.size());
    const double dt = e.dt();
    const double kt_ratio = e.scene().contact.tangential_stiffness_ratio;
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double* z = p.z.data();
    const double* vx = p.vx.data();
    const double* vy = p.vy.data();
    const double* vz = p.vz.data();
    const double* wx = p.wx.data();
    const double* wy = p.wy.data();
    const double* wz = p.wz.data();
    const double* rad = p.radius.data();
    const double* im = p.inv_mass.data();
    const int* sp = p.species.data();
    double* pfx = pa.fx.data();
    double* pfy = pa.fy.data();
    double* pfz = pa.fz.data();
    double* ptx = pa.tx.data();
    double* pty = pa.ty.data();
    double* ptz = pa.tz.data();
    // Phase 1: every listed pair independently (no shared writes).
#pragma omp parallel for schedule(static) num_threads(e.threads())
    for (int i = 0; i < n; ++i) {
      const double xi = x[i], yi = y[i], zi = z[i], ri = rad[i];
      for (int k = row_start[i]; k < row_start[i + 1]; ++k) {
        const int j = pair_j[k];
        const double dx = x[j] - xi, dy = y[j] - yi, dz = z[j] - zi;
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double rs = ri + rad[j];
        if (d2 >= rs * rs) {
          pfx[k] = pfy[k] = pfz[k] = 0.0;
          if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
            ptx[k] = pty[k] = ptz[k] = 0.0;
          }
          if constexpr (std::is_same_v<Tangential, CundallHistory>) {
            pa.hx[k] = pa.hy[k] = pa.hz[k] = 0.0;
          }
          continue;
        }
        const double d = std::sqrt(d2);
        const double inv_d = 1.0 / d;
        const Vec3 nrm{dx * inv_d, dy * inv_d, dz * inv_d};
        Vec3 v_rel{vx[j] - vx[i], vy[j] - vy[i], vz[j] - vz[i]};
        if constexpr (kRotation) {
          const Vec3 w{ri * wx[i] + rad[j] * wx[j], ri * wy[i] + rad[j] * wy[j],
                       ri * wz[i] + rad[j] * wz[j]};
          v_rel = v_rel - cross(w, nrm);
        }
        const PairCoefficients& c = e.coefficients(sp[i], sp[j]);
        Vec3 f, t;
        Vec3 h;
        if constexpr (std::is_same_v<Tangential, CundallHistory>)
          h = {pa.hx[k], pa.hy[k], pa.hz[k]};
        contact_force<Normal, Tangential, kRotation>(nrm, rs - d, v_rel, c, im[i] + im[j], dt,
                                                     kt_ratio, &h, f, t);
        pfx[k] = f.x;
        pfy[k] = f.y;
        pfz[k] = f.z;
        if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
          ptx[k] = t.x;
          pty[k] = t.y;
          ptz[k] = t.z;
        }
        if constexpr (std::is_same_v<Tangential, CundallHistory>) {
          pa.hx[k] = h.x;
          pa.hy[k] = h.y;
          pa.hz[k] = h.z;
        }
      }
    }
    // Phase 2: every grain sums its pairs in a fixed order (its row, then its column).
    double* fx = p.fx.data();
    double* fy = p.fy.data();
    double* fz = p.fz.data();
    double* tx = p.tx.data();
    double* ty = p.ty.data();
    double* tz = p.tz.data();
    const int* col_start = e.col_start_data();
    const int* col_pairs = e.col_pairs_data();
#pragma omp parallel for schedule(static) num_threads(e.threads())
    for (int i = 0; i < n; ++i) {
      double sx = 0.0, sy = 0.0, sz = 0.0, ux = 0.0, uy = 0.0, uz = 0.0;
      for (int k = row_start[i]; k < row_start[i + 1]; ++k) {
        sx += pfx[k];
        sy += pfy[k];
        sz += pfz[k];
        if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
          ux += ptx[k];
          uy += pty[k];
          uz += ptz[k];
        }
      }
      for (int c = col_start[i]; c < col_start[i + 1]; ++c) {
        const int k = col_pairs[c];
        sx -= pfx[k];
        sy -= pfy[k];
        sz -= pfz[k];
        if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
          ux += ptx[k];
          uy += pty[k];
          uz += ptz[k];
        }
      }
      fx[i] = sx;
      fy[i] = sy;
      fz[i] = sz;
      if constexpr (kRotation) {
        const double r = rad[i];
        tx[i] = r * ux;
        ty[i] = r * uy;
        tz[i] = r * uz;
      }
    }
  }
};

}  // namespace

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
  pairs_->history = scene_.contact.tangential == TangentialModel::cundall;
  dispatch_contact_model(
      scene_.contact.normal, scene_.contact.tangential, scene_.contact.rotation,
      [&]<class N, class T, bool R>() { kernel_ = std::make_unique<PairKernelImpl<N, T, R>>(); });
  phase_effects_.resize(kPhaseCount);
  // Kernel-level effects are reported, the force/motion effects are assembled from the registry.
  for (const EffectRow& row : effect_registry()) {
    if (!row.declared(scene_)) continue;
    if (row.kind == EffectKind::kernel) {
      kernel_effects_.push_back(row.name);
    } else if (row.make && row.assembled_by_engine) {
      for (auto& effect : row.make(scene_, *this)) add_effect(std::move(effect));
    }
  }
}

Engine::~Engine() = default;

void Engine::add_effect(std::unique_ptr<Effect> effect) {
  phase_effects_[int(effect->phase())].push_back(effect.get());
  effects_.push_back(std::move(effect));
  forces_valid_ = false;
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
  kernel_->pair_forces(*this);
  run_phase(Phase::wall_forces);
  run_phase(Phase::body_forces);
  run_phase(Phase::intruder_forces);
  forces_valid_ = true;
}

void Engine::step() {
  if (!forces_valid_) {
    run_phase(Phase::intruder_motion);
    compute_forces();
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
  kernel_->pair_forces(*this);
  run_phase(Phase::pair_forces);
  run_phase(Phase::wall_forces);
  run_phase(Phase::body_forces);
  run_phase(Phase::intruder_forces);
  kick();
  run_phase(Phase::kick);
  run_phase(Phase::intruder_dynamics);
  run_phase(Phase::record);
  if (steps_ % 100 == 0) check_safety();
  run_phase(Phase::safety);
}

void Engine::run(std::int64_t steps) {
  for (std::int64_t s = 0; s < steps; ++s) step();
}

void Engine::kick_drift() {
  const int n = int(p_.size());
  const double h = 0.5 * options_.dt_s;
  const double dt = options_.dt_s;
  double max_d2 = 0.0;
  const bool rot = scene_.contact.rotation;
  Particles& p = p_;
  const double* x0 = x0_.data();
  const double* y0 = y0_.data();
  const double* z0 = z0_.data();
#pragma omp parallel for schedule(static) reduction(max : max_d2) num_threads(threads_)
  for (int i = 0; i < n; ++i) {
    const double a = h * p.inv_mass[i];
    p.vx[i] += a * p.fx[i];
    p.vy[i] += a * p.fy[i];
    p.vz[i] += a * p.fz[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
    if (rot) {
      const double b = h * p.inv_inertia[i];
      p.wx[i] += b * p.tx[i];
      p.wy[i] += b * p.ty[i];
      p.wz[i] += b * p.tz[i];
    }
    const double dx = p.x[i] - x0[i], dy = p.y[i] - y0[i], dz = p.z[i] - z0[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  max_displacement2_ = max_d2;
}

void Engine::kick() {
  const int n = int(p_.size());
  const double h = 0.5 * options_.dt_s;
  const bool rot = scene_.contact.rotation;
  Particles& p = p_;
#pragma omp parallel for schedule(static) num_threads(threads_)
  for (int i = 0; i < n; ++i) {
    const double a = h * p.inv_mass[i];
    p.vx[i] += a * p.fx[i];
    p.vy[i] += a * p.fy[i];
    p.vz[i] += a * p.fz[i];
    if (rot) {
      const double b = h * p.inv_inertia[i];
      p.wx[i] += b * p.tx[i];
      p.wy[i] += b * p.ty[i];
      p.wz[i] += b * p.tz[i];
    }
  }
}

void Engine::build_neighbours() {
  const int n = int(p_.size());
  ++builds_;
  force_rebuild_ = false;
  max_displacement2_ = 0.0;
  if (n == 0) {
    row_start_.assign(1, 0);
    col_start_.assign(1, 0);
    pair_j_.clear();
    col_pairs_.clear();
    pairs_->resize(0);
    return;
  }
  double r_max = 0.0;
  double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                  std::numeric_limits<double>::max()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, p_.radius[i]);
    const double q[3] = {p_.x[i], p_.y[i], p_.z[i]};
    for (int d = 0; d < 3; ++d) {
      if (!std::isfinite(q[d])) throw BlowUp("a grain position is not finite (NaN or inf)");
      lo[d] = std::min(lo[d], q[d]);
      hi[d] = std::max(hi[d], q[d]);
    }
  }
  const double skin = options_.skin_m;
  cell_size_ = 2.0 * r_max + skin;
  double cell_length[3];
  for (int d = 0; d < 3; ++d) {
    const double extent = hi[d] - lo[d];
    cells_[d] = std::max(1, int(std::min(1024.0, std::floor(extent / cell_size_))));
    cell_length[d] = std::max(cell_size_, extent / cells_[d]);
  }
  const int cell_count = cells_[0] * cells_[1] * cells_[2];
  auto cell_index = [&](int i) {
    const double q[3] = {p_.x[i], p_.y[i], p_.z[i]};
    int c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = std::clamp(int((q[d] - lo[d]) / cell_length[d]), 0, cells_[d] - 1);
    }
    return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0];
  };
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) cell_of_[i] = cell_index(i);
  // Counting sort by cell: the order grains are stored in (reordering, for locality) and the
  // start of each cell's range.
  cell_start_.assign(cell_count + 1, 0);
  for (int i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (int c = 0; c < cell_count; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_order_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) cell_order_[fill[cell_of_[i]]++] = i;
  }
  // Cundall history of the old list, in (first, second) order of the NEW indices.
  struct Carried {
    int a, b;
    double hx, hy, hz;
  };
  std::vector<Carried> carried;
  const bool reorder = options_.reorder_every > 0 && (builds_ - 1) % options_.reorder_every == 0;
  std::vector<int> old_to_new(n);
  if (reorder) {
    for (int i = 0; i < n; ++i) old_to_new[cell_order_[i]] = i;
  } else {
    std::iota(old_to_new.begin(), old_to_new.end(), 0);
  }
  if (pairs_->history && !pair_j_.empty() && row_start_.size() == std::size_t(n) + 1) {
    for (int i = 0; i < n; ++i) {
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
        if (pairs_->hx[k] == 0.0 && pairs_->hy[k] == 0.0 && pairs_->hz[k] == 0.0) continue;
        int a = old_to_new[i], b = old_to_new[pair_j_[k]];
        double s = 1.0;
        if (a > b) std::swap(a, b), s = -1.0;
        carried.push_back({a, b, s * pairs_->hx[k], s * pairs_->hy[k], s * pairs_->hz[k]});
      }
    }
    std::sort(carried.begin(), carried.end(), [](const Carried& l, const Carried& r) {
      return std::tie(l.a, l.b) < std::tie(r.a, r.b);
    });
  }
  if (reorder) {
    p_.permute(cell_order_);
    for (auto& e : effects_) e->on_reorder(cell_order_);
    std::vector<int> sorted_cells(n);
    for (int i = 0; i < n; ++i) sorted_cells[i] = cell_of_[cell_order_[i]];
    cell_of_.swap(sorted_cells);
    std::iota(cell_order_.begin(), cell_order_.end(), 0);
  }
  // Cell ranges now refer to cell_order_ (identity after a reorder).
  const double* x = p_.x.data();
  const double* y = p_.y.data();
  const double* z = p_.z.data();
  const double* r = p_.radius.data();
  row_start_.assign(n + 1, 0);
  pair_j_.clear();
  std::vector<int> candidates;
  for (int i = 0; i < n; ++i) {
    const int c = cell_of_[i];
    const int cx = c % cells_[0], cy = (c / cells_[0]) % cells_[1],
              cz = c / (cells_[0] * cells_[1]);
    candidates.clear();
    for (int dz = -1; dz <= 1; ++dz) {
      const int z2 = cz + dz;
      if (z2 < 0 || z2 >= cells_[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y2 = cy + dy;
        if (y2 < 0 || y2 >= cells_[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x2 = cx + dx;
          if (x2 < 0 || x2 >= cells_[0]) continue;
          const int cell = (z2 * cells_[1] + y2) * cells_[0] + x2;
          for (int s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
            const int j = cell_order_[s];
            if (j <= i) continue;
            const double ddx = x[j] - x[i], ddy = y[j] - y[i], ddz = z[j] - z[i];
            const double reach = r[i] + r[j] + skin;
            if (ddx * ddx + ddy * ddy + ddz * ddz < reach * reach) candidates.push_back(j);
          }
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    pair_j_.insert(pair_j_.end(), candidates.begin(), candidates.end());
    row_start_[i + 1] = int(pair_j_.size());
  }
  // Transpose: for each grain, the pairs where it is the second member, in pair order.
  col_start_.assign(n + 1, 0);
  for (int j : pair_j_) ++col_start_[j + 1];
  for (int i = 0; i < n; ++i) col_start_[i + 1] += col_start_[i];
  col_pairs_.resize(pair_j_.size());
  {
    std::vector<int> fill(col_start_.begin(), col_start_.end() - 1);
    for (int k = 0; k < int(pair_j_.size()); ++k) col_pairs_[fill[pair_j_[k]]++] = k;
  }
  pairs_->resize(pair_j_.size());
  if (!carried.empty()) {
    for (int i = 0; i < n; ++i) {
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
        const Carried key{i, pair_j_[k], 0, 0, 0};
        auto it = std::lower_bound(carried.begin(), carried.end(), key,
                                   [](const Carried& l, const Carried& rr) {
                                     return std::tie(l.a, l.b) < std::tie(rr.a, rr.b);
                                   });
        if (it != carried.end() && it->a == i && it->b == pair_j_[k]) {
          pairs_->hx[k] = it->hx;
          pairs_->hy[k] = it->hy;
          pairs_->hz[k] = it->hz;
        }
      }
    }
  }
  x0_ = p_.x;
  y0_ = p_.y;
  z0_ = p_.z;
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
  for (int i = 0; i < n && !row_start_.empty(); ++i) {
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) {
      const int j = pair_j_[k];
      const double dx = p_.x[j] - p_.x[i], dy = p_.y[j] - p_.y[i], dz = p_.z[j] - p_.z[i];
      const double delta = p_.radius[i] + p_.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta > 0.0) worst = std::max(worst, delta / std::min(p_.radius[i], p_.radius[j]));
    }
  }
  for (const Wall& w : walls_) {
    for (int i = 0; i < n; ++i) {
      const double dist = dot(Vec3{p_.x[i], p_.y[i], p_.z[i]} - w.point, w.normal);
      worst = std::max(worst, (p_.radius[i] - dist) / p_.radius[i]);
    }
  }
  return worst;
}

int Engine::contacts() const {
  int count = 0;
  for (std::size_t k = 0; k < pair_j_.size(); ++k) {
    count += pairs_->fx[k] != 0.0 || pairs_->fy[k] != 0.0 || pairs_->fz[k] != 0.0;
  }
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
  bytes +=
      (row_start_.capacity() + pair_j_.capacity() + col_start_.capacity() + col_pairs_.capacity() +
       cell_of_.capacity() + cell_order_.capacity() + cell_start_.capacity()) *
      sizeof(int);
  bytes += (x0_.capacity() * 3) * sizeof(double);
  bytes += pairs_->bytes();
  for (const auto& e : effects_) bytes += e->bytes();
  return bytes;
}

}  // namespace scincus::dem
