// Body–box contact geometry and the grain–body contact kernels shared by the rod and the swimmer.
#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/contact_law.hpp"
#include "dem/intruders.hpp"
#include "dem/intruders_internal.hpp"

namespace scincus::dem {

bool sphere_box_contact(const BodyBox& box, Vec3 centre, double radius, Vec3& point, Vec3& normal,
                        double& overlap) {
  const Vec3 d = centre - box.centre;
  const double local[3] = {dot(d, box.axis[0]), dot(d, box.axis[1]), dot(d, box.axis[2])};
  const double half[3] = {box.half.x, box.half.y, box.half.z};
  double q[3];
  bool inside = true;
  for (int a = 0; a < 3; ++a) {
    q[a] = std::clamp(local[a], -half[a], half[a]);
    if (q[a] != local[a]) inside = false;
  }
  if (inside) {
    // Centre inside the box (only under deep penetration): push out through the nearest face.
    int best = 0;
    double depth = half[0] - std::abs(local[0]);
    for (int a = 1; a < 3; ++a) {
      const double da = half[a] - std::abs(local[a]);
      if (da < depth) depth = da, best = a;
    }
    const double s = local[best] >= 0.0 ? 1.0 : -1.0;
    q[best] = s * half[best];
    normal = s * box.axis[best];
    overlap = radius + depth;
  } else {
    const Vec3 diff{local[0] - q[0], local[1] - q[1], local[2] - q[2]};
    const double dist2 = dot(diff, diff);
    if (dist2 >= radius * radius) return false;
    const double dist = std::sqrt(dist2);
    const Vec3 n_local = (1.0 / dist) * diff;
    normal = n_local.x * box.axis[0] + n_local.y * box.axis[1] + n_local.z * box.axis[2];
    overlap = radius - dist;
  }
  point = box.centre + q[0] * box.axis[0] + q[1] * box.axis[1] + q[2] * box.axis[2];
  return true;
}

namespace {

double bounding_radius(const BodyBox& b) {
  return norm(b.half);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// Grain–box contacts of a set of boxes; the grain forces are added, the body forces and torques
// (about each box centre) returned, and δ/r of each contact listed in `overlaps`. Serial over
// grains, so the body sums have a fixed order.
template <class Normal, class Tangential, bool kRotation>
void body_contacts(Engine& e, const std::vector<BodyBox>& boxes, std::vector<Vec3>& force,
                   std::vector<Vec3>& torque, std::vector<double>& overlaps) {
  Particles& p = e.particles();
  force.assign(boxes.size(), Vec3{});
  torque.assign(boxes.size(), Vec3{});
  overlaps.clear();
  std::vector<double> reach(boxes.size());
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  for (std::size_t b = 0; b < boxes.size(); ++b) reach[b] = bounding_radius(boxes[b]) + r_max;
  // The axis-aligned box around every segment's reach sphere: a grain outside it touches no
  // segment, so each grain pays one box test instead of one sphere test per segment (a 50-segment
  // swimmer in 6 × 10⁴ grains spent as long here as in the pair kernel). The visiting order, and
  // so every sum, is unchanged.
  Vec3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const Vec3& c = boxes[b].centre;
    lo = {std::min(lo.x, c.x - reach[b]), std::min(lo.y, c.y - reach[b]),
          std::min(lo.z, c.z - reach[b])};
    hi = {std::max(hi.x, c.x + reach[b]), std::max(hi.y, c.y + reach[b]),
          std::max(hi.z, c.z + reach[b])};
  }
  const double mu = e.scene().contact.body_mu;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 c{p.x[i], p.y[i], p.z[i]};
    // Negated so that a NaN position is not skipped (it must reach the blow-up check).
    if (!(c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y && c.z >= lo.z && c.z <= hi.z) &&
        std::isfinite(c.x + c.y + c.z)) {
      continue;
    }
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const Vec3 d = c - boxes[b].centre;
      if (dot(d, d) > reach[b] * reach[b]) continue;
      Vec3 point, normal;
      double overlap = 0.0;
      if (!sphere_box_contact(boxes[b], c, p.radius[i], point, normal, overlap)) continue;
      const Vec3 n_ij = (-1.0) * normal;  // from the grain towards the body
      const double r = p.radius[i];
      overlaps.push_back(overlap / r);
      const Vec3 arm = point - boxes[b].centre;
      Vec3 v_rel = boxes[b].velocity + cross(boxes[b].angular_velocity, arm) -
                   Vec3{p.vx[i], p.vy[i], p.vz[i]};
      if constexpr (kRotation) {
        v_rel = v_rel - cross(Vec3{r * p.wx[i], r * p.wy[i], r * p.wz[i]}, n_ij);
      }
      const PairCoefficients& g = e.wall_coefficients(p.species[i]);
      const PairCoefficients coefficients{g.k, g.g_n, mu};
      Vec3 f, t;
      contact_force<Normal, Tangential, kRotation>(n_ij, overlap, v_rel, coefficients,
                                                   p.inv_mass[i], e.dt(), 0.0, nullptr, f, t);
      p.fx[i] += f.x;
      p.fy[i] += f.y;
      p.fz[i] += f.z;
      if constexpr (kRotation && !std::is_same_v<Tangential, NoFriction>) {
        p.tx[i] += r * t.x;
        p.ty[i] += r * t.y;
        p.tz[i] += r * t.z;
      }
      force[b] = force[b] - f;
      torque[b] = torque[b] - cross(arm, f);
    }
  }
}
}  // namespace

BodyContactFn choose_body_contacts(const Scene& scene) {
  BodyContactFn fn = nullptr;
  const TangentialModel t = scene.contact.tangential == TangentialModel::cundall
                                ? TangentialModel::coulomb
                                : scene.contact.tangential;
  dispatch_contact_model(scene.contact.normal, t, scene.contact.rotation,
                         [&]<class N, class T, bool R>() {
                           if constexpr (!std::is_same_v<T, CundallHistory>) {
                             fn = &body_contacts<N, T, R>;
                           }
                         });
  return fn;
}

int remove_overlapping(Particles& grains, const std::vector<BodyBox>& boxes) {
  std::vector<int> keep;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    bool hit = false;
    for (const auto& b : boxes) {
      Vec3 point, normal;
      double overlap;
      if (sphere_box_contact(b, {grains.x[i], grains.y[i], grains.z[i]}, grains.radius[i], point,
                             normal, overlap)) {
        hit = true;
        break;
      }
    }
    if (!hit) keep.push_back(int(i));
  }
  const int removed = int(grains.size() - keep.size());
  if (removed) grains.permute(keep);
  return removed;
}

}  // namespace scincus::dem
