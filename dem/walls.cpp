// Container walls (planes) and gravity: the force effects the engine assembles itself.
#include <algorithm>
#include <string>

#include "dem/contact_law.hpp"
#include "dem/effect_registry.hpp"

namespace scincus::dem {
namespace {

// One declared plane. Uses the grain–grain kernel variant with the wall as a body of infinite mass
// and radius; the Cundall history per grain follows reordering.
template <class Normal, class Tangential, bool kRotation>
class WallContacts final : public GrainRangeEffect {
 public:
  WallContacts(Wall wall, std::size_t grains)
      : wall_(std::move(wall)), name_("Wall:" + wall_.name) {
    if constexpr (std::is_same_v<Tangential, CundallHistory>) {
      hx_.assign(grains, 0.0);
      hy_.assign(grains, 0.0);
      hz_.assign(grains, 0.0);
    }
  }
  std::string_view name() const override { return name_; }
  Phase phase() const override { return Phase::wall_forces; }
  std::size_t bytes() const override {
    return hx_.capacity() * 3 * sizeof(double) + near_.capacity() * sizeof(int);
  }
  void on_reorder(const std::vector<int>& new_to_old) override {
    if constexpr (std::is_same_v<Tangential, CundallHistory>) {
      std::vector<double> scratch(new_to_old.size());
      for (auto* v : {&hx_, &hy_, &hz_}) {
        for (std::size_t i = 0; i < new_to_old.size(); ++i)
          scratch[i] = (*v)[std::size_t(new_to_old[i])];
        v->swap(scratch);
      }
    }
  }
  void prepare(Engine& e) override {
    if (e.neighbour_builds() != listed_at_build_) list_near(e);
  }
  // The near grains in [lo, hi): near_ is in ascending grain order.
  void apply_range(Engine& e, int lo, int hi) override {
    Particles& p = e.particles();
    const int* near = near_.data();
    const int begin = int(std::lower_bound(near_.begin(), near_.end(), lo) - near_.begin());
    const int count = int(std::lower_bound(near_.begin(), near_.end(), hi) - near_.begin());
    const Vec3 nw = wall_.normal;
    const Vec3 n_ij = (-1.0) * nw;  // from the grain towards the wall
    const double px = wall_.point.x, py = wall_.point.y, pz = wall_.point.z;
    const double dt = e.dt();
    const double kt_ratio = e.scene().contact.tangential_stiffness_ratio;
    for (int q = begin; q < count; ++q) {
      const int i = near[q];
      const double dist = (p.x[i] - px) * nw.x + (p.y[i] - py) * nw.y + (p.z[i] - pz) * nw.z;
      const double r = p.radius[i];
      if (dist >= r) {
        if constexpr (std::is_same_v<Tangential, CundallHistory>) hx_[i] = hy_[i] = hz_[i] = 0.0;
        continue;
      }
      Vec3 v_rel{-p.vx[i], -p.vy[i], -p.vz[i]};
      if constexpr (kRotation) {
        v_rel = v_rel - cross(Vec3{r * p.wx[i], r * p.wy[i], r * p.wz[i]}, n_ij);
      }
      Vec3 f, t, h;
      if constexpr (std::is_same_v<Tangential, CundallHistory>) h = {hx_[i], hy_[i], hz_[i]};
      contact_force<Normal, Tangential, kRotation>(n_ij, r - dist, v_rel,
                                                   e.wall_coefficients(p.species[i]), p.inv_mass[i],
                                                   dt, kt_ratio, &h, f, t);
      p.fx[i] += f.x;
      p.fy[i] += f.y;
      p.fz[i] += f.z;
      if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
        p.tx[i] += r * t.x;
        p.ty[i] += r * t.y;
        p.tz[i] += r * t.z;
      }
      if constexpr (std::is_same_v<Tangential, CundallHistory>) {
        hx_[i] = h.x;
        hy_[i] = h.y;
        hz_[i] = h.z;
      }
    }
  }

 private:
  // The grains within a radius plus the skin of the plane at the last neighbour build: no other
  // grain can reach it before the next build (each moves less than skin/2 in between).
  void list_near(const Engine& e) {
    listed_at_build_ = e.neighbour_builds();
    const Particles& p = e.particles();
    const Vec3 nw = wall_.normal;
    const double reach = e.skin();
    near_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dist = (p.x[i] - wall_.point.x) * nw.x + (p.y[i] - wall_.point.y) * nw.y +
                          (p.z[i] - wall_.point.z) * nw.z;
      // NaN positions stay listed so that they reach the blow-up check.
      if (!(dist >= p.radius[i] + reach)) {
        near_.push_back(int(i));
      } else if constexpr (std::is_same_v<Tangential, CundallHistory>) {
        hx_[i] = hy_[i] = hz_[i] = 0.0;
      }
    }
  }

  Wall wall_;
  std::string name_;
  std::vector<double> hx_, hy_, hz_;
  std::vector<int> near_;
  std::int64_t listed_at_build_ = -1;
};

class Gravity final : public Effect {
 public:
  explicit Gravity(Vec3 g) : gx_(g.x), gy_(g.y), gz_(g.z) {}
  std::string_view name() const override { return "Gravity"; }
  Phase phase() const override { return Phase::body_forces; }
  void apply(Engine& e) override {
    Particles& p = e.particles();
    const int n = int(p.size());
#pragma omp parallel for schedule(static) num_threads(e.threads())
    for (int i = 0; i < n; ++i) {
      p.fx[i] += p.mass[i] * gx_;
      p.fy[i] += p.mass[i] * gy_;
      p.fz[i] += p.mass[i] * gz_;
    }
  }

 private:
  double gx_, gy_, gz_;
};

}  // namespace

std::vector<std::unique_ptr<Effect>> make_walls(const Scene& scene, Engine& engine,
                                                const SetupContext&) {
  std::vector<std::unique_ptr<Effect>> out;
  for (const Wall& wall : engine.walls()) {
    dispatch_contact_model(
        scene.contact.normal, scene.contact.tangential, scene.contact.rotation,
        [&]<class N, class T, bool R>() {
          out.push_back(std::make_unique<WallContacts<N, T, R>>(wall, engine.particles().size()));
        });
  }
  return out;
}

std::vector<std::unique_ptr<Effect>> make_gravity(const Scene&, Engine&,
                                                  const SetupContext& setup) {
  std::vector<std::unique_ptr<Effect>> out;
  out.push_back(std::make_unique<Gravity>(setup.gravity_m_s2));
  return out;
}

}  // namespace scincus::dem
