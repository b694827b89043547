#include "dem/bed.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <unordered_map>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "core/units.hpp"
#include "dem/effect_registry.hpp"
#include "dem/intruders.hpp"

namespace scincus::dem {
namespace {

double species_mass(const SpeciesSettings& s) {
  const double r = 0.5 * s.diameter_m;
  return s.density_kg_m3 * 4.0 / 3.0 * core::kPi * r * r * r;
}

double max_diameter(const Scene& scene) {
  double d = 0.0;
  for (const auto& s : scene.species) d = std::max(d, s.diameter_m);
  return d;
}

}  // namespace

double scene_grain_collision_time(const Scene& scene) {
  double t_c = std::numeric_limits<double>::max();
  const double v = scene.run.expected_speed_m_s;
  for (const auto& a : scene.species) {
    for (const auto& b : scene.species) {
      const double ma = species_mass(a), mb = species_mass(b);
      const double m_eff = ma * mb / (ma + mb);
      const double k = 0.5 * (a.k + b.k);
      const double t = scene.contact.normal == NormalModel::hertz
                           ? hertz_collision_time(m_eff, k, v)
                           : linear_collision_time(m_eff, k);
      t_c = std::min(t_c, t);
    }
  }
  return t_c;
}

std::optional<double> scene_body_collision_time(const Scene& scene) {
  if (scene.intruders.empty() && !scene.swimmer) return std::nullopt;
  // A grain moving at the expected speed meets a body surface moving at its largest speed; the
  // body is infinitely massive (m_eff = the grain's mass) and has the grain's own stiffness (as
  // in the body-contact kernel, dem/body_contacts.cpp).
  const double v = scene.run.expected_speed_m_s + scene_body_speed(scene);
  double t_c = std::numeric_limits<double>::max();
  for (const auto& a : scene.species) {
    const double t = scene.contact.normal == NormalModel::hertz
                         ? hertz_collision_time(species_mass(a), a.k, v)
                         : linear_collision_time(species_mass(a), a.k);
    t_c = std::min(t_c, t);
  }
  return t_c;
}

double scene_collision_time(const Scene& scene) {
  const double grains = scene_grain_collision_time(scene);
  const auto body = scene_body_collision_time(scene);
  return body ? std::min(grains, *body) : grains;
}

double scene_time_step(const Scene& scene) {
  return scene.run.dt_fraction * scene_collision_time(scene);
}

double scene_skin(const Scene& scene) {
  return scene.run.skin_over_diameter * max_diameter(scene);
}

Particles generate_grains(const Scene& scene) {
  const auto& bed = scene.bed;
  const auto& box = scene.container.size_m;
  std::mt19937_64 rng(std::uint64_t(bed.seed));
  // Species by number fraction.
  double total_fraction = 0.0;
  for (const auto& s : scene.species) total_fraction += s.number_fraction;
  std::vector<int> species(std::size_t(bed.count));
  double volume = 0.0;
  {
    std::uniform_real_distribution<double> u(0.0, total_fraction);
    for (int i = 0; i < bed.count; ++i) {
      const double pick = u(rng);
      double acc = 0.0;
      int chosen = int(scene.species.size()) - 1;
      for (std::size_t s = 0; s < scene.species.size(); ++s) {
        acc += scene.species[s].number_fraction;
        if (pick < acc) {
          chosen = int(s);
          break;
        }
      }
      species[std::size_t(i)] = chosen;
      const double r = 0.5 * scene.species[std::size_t(chosen)].diameter_m;
      volume += 4.0 / 3.0 * core::kPi * r * r * r;
    }
  }
  const double d_max = max_diameter(scene);
  const double margin = 0.5 * d_max * 1.01;
  const double lo[3] = {margin, margin, margin};
  const double hi_xy[2] = {box[0] - margin, box[1] - margin};
  const double area = (hi_xy[0] - lo[0]) * (hi_xy[1] - lo[1]);
  const double height =
      bed.fill_height_m > 0.0 ? bed.fill_height_m : volume / (area * bed.insert_packing_fraction);
  if (area <= 0.0) {
    throw core::InputError(scene.file.string(), "container.size_m", "",
                           "a box wider than one grain");
  }
  // Largest first (insertion succeeds more often), in a hash grid of d_max cells.
  std::vector<int> order(std::size_t(bed.count));
  for (int i = 0; i < bed.count; ++i) order[std::size_t(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return scene.species[std::size_t(species[std::size_t(a)])].diameter_m >
           scene.species[std::size_t(species[std::size_t(b)])].diameter_m;
  });
  Particles grains;
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  auto key = [&](double x, double y, double z) {
    const std::int64_t ix = std::int64_t(std::floor(x / d_max));
    const std::int64_t iy = std::int64_t(std::floor(y / d_max));
    const std::int64_t iz = std::int64_t(std::floor(z / d_max));
    return (iz * 4096 + iy) * 4096 + ix;
  };
  std::uniform_real_distribution<double> ux(lo[0], hi_xy[0]), uy(lo[1], hi_xy[1]),
      uz(lo[2], lo[2] + height);
  for (int idx : order) {
    const auto& s = scene.species[std::size_t(species[std::size_t(idx)])];
    const double r = 0.5 * s.diameter_m;
    bool placed = false;
    for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
      const double x = ux(rng), y = uy(rng), z = uz(rng);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz) {
        for (int dy = -1; dy <= 1 && free; ++dy) {
          for (int dx = -1; dx <= 1 && free; ++dx) {
            auto it = grid.find(key(x + dx * d_max, y + dy * d_max, z + dz * d_max));
            if (it == grid.end()) continue;
            for (int j : it->second) {
              const double ex = grains.x[std::size_t(j)] - x, ey = grains.y[std::size_t(j)] - y,
                           ez = grains.z[std::size_t(j)] - z;
              const double reach = r + grains.radius[std::size_t(j)];
              if (ex * ex + ey * ey + ez * ez < reach * reach) {
                free = false;
                break;
              }
            }
          }
        }
      }
      if (!free) continue;
      grid[key(x, y, z)].push_back(int(grains.size()));
      grains.add(x, y, z, r, species[std::size_t(idx)], s.density_kg_m3);
      placed = true;
    }
    if (!placed) {
      throw core::InputError(scene.file.string(), "bed.insert_packing_fraction",
                             core::format_value(bed.insert_packing_fraction),
                             "a looser insertion (a grain found no free place in 10000 tries)");
    }
  }
  return grains;
}

namespace {

int match_species(const Scene& scene, double r) {
  int best = -1;
  double best_error = 0.02;
  for (std::size_t s = 0; s < scene.species.size(); ++s) {
    const double err = std::abs(r / (0.5 * scene.species[s].diameter_m) - 1.0);
    if (err <= best_error) best_error = err, best = int(s);
  }
  return best;
}

void add_row(Particles& grains, const Scene& scene, const std::string& file, std::size_t row,
             double x, double y, double z, double r) {
  const std::string field = "row " + std::to_string(row + 1);
  for (double v : {x, y, z, r}) {
    if (!std::isfinite(v)) throw core::InputError(file, field, core::format_value(v), "finite");
  }
  if (!(r > 0.0)) throw core::InputError(file, field + ", r", core::format_value(r), "radius > 0");
  const int s = match_species(scene, r);
  if (s < 0) {
    throw core::InputError(file, field + ", r", core::format_value(r),
                           "a radius of a declared species (within 2 %)");
  }
  grains.add(x, y, z, r, s, scene.species[std::size_t(s)].density_kg_m3);
}

}  // namespace

Particles read_bed(const std::filesystem::path& path, const Scene& scene) {
  Particles grains;
  const std::string file = path.string();
  const std::string ext = path.extension().string();
  if (ext == ".csv" || ext == ".txt") {
    std::istringstream in(core::read_text_file(path));
    std::string line;
    std::size_t row = 0;
    bool header = false;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        header = true;
        if (line.rfind("x,y,z,r", 0) != 0) {
          throw core::InputError(file, "header", line, "x,y,z,r");
        }
        continue;
      }
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream fields(line);
      double x, y, z, r;
      if (!(fields >> x >> y >> z >> r)) {
        throw core::InputError(file, "row " + std::to_string(row + 1), line,
                               "four numbers x,y,z,r");
      }
      add_row(grains, scene, file, row++, x, y, z, r);
    }
  } else {
    const core::Hdf5File h5(path, core::Hdf5File::Mode::read);
    std::vector<std::uint64_t> dims;
    const auto values = h5.read_doubles("/bed/particles", 2, &dims);
    if (dims[1] != 4) {
      throw core::InputError(file, "/bed/particles", std::to_string(dims[1]) + " columns",
                             "N x 4 (x, y, z, r)");
    }
    for (std::size_t i = 0; i < dims[0]; ++i) {
      add_row(grains, scene, file, i, values[4 * i], values[4 * i + 1], values[4 * i + 2],
              values[4 * i + 3]);
    }
  }
  if (grains.size() == 0) throw core::InputError(file, "particles", "0", "at least one grain");
  return grains;
}

void write_bed(const std::filesystem::path& path, const Particles& grains, const Scene& scene,
               double packing) {
  // Rows in grain id order, so a bed file does not depend on the internal reordering.
  std::vector<int> order(grains.size());
  for (std::size_t i = 0; i < grains.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return grains.id[std::size_t(a)] < grains.id[std::size_t(b)]; });
  core::RowMatrix rows(Eigen::Index(grains.size()), 4);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t i = std::size_t(order[n]);
    rows(Eigen::Index(n), 0) = grains.x[i];
    rows(Eigen::Index(n), 1) = grains.y[i];
    rows(Eigen::Index(n), 2) = grains.z[i];
    rows(Eigen::Index(n), 3) = grains.radius[i];
  }
  core::TrialOutput out(path, /*keep_existing=*/false);
  auto& h5 = out.file();
  h5.ensure_group("/bed");
  core::write_matrix(h5, "/bed/particles", rows, "m");
  h5.write_attribute("/bed", "columns", std::string("x,y,z,r"));
  h5.write_attribute("/bed", "packing_fraction", packing);
  h5.write_attribute("/bed", "surface_z_m", bed_surface_z(grains));
  h5.write_attribute("/bed", "count", std::int64_t(grains.size()));
  core::write_settings(h5, "/bed/container", scene.container);
  out.commit();
}

OverlapHistogram check_initial_overlaps(const Particles& grains, const Scene& scene,
                                        const std::string& source) {
  EngineOptions options;
  options.dt_s = scene_time_step(scene);
  options.skin_m = scene_skin(scene);
  Scene bare = scene;
  bare.gravity.reset();
  bare.intruders.clear();
  bare.swimmer.reset();
  Engine engine(bare, grains, options);
  engine.compute_forces();
  OverlapHistogram histogram;
  engine.add_overlaps(histogram);
  const double p99 = histogram.p99(), worst = histogram.max();
  const auto& run = scene.run;
  if (p99 > run.overlap_p99_limit || worst > run.max_initial_overlap) {
    // The count above 1 % says how widespread the overlap is.
    const std::int64_t above = histogram.count_at_least(0.01);
    throw core::InputError(
        source, "initial overlaps",
        std::to_string(above) + " contacts overlap more than 1 % of a radius; 99th percentile " +
            core::format_value(p99) + ", the largest " + core::format_value(worst) + " of a radius",
        "a bed at rest with the 99th percentile of overlap / radius at most run.overlap_p99_limit "
        "= " +
            core::format_value(run.overlap_p99_limit) + " and the largest at most " +
            "run.max_initial_overlap = " + core::format_value(run.max_initial_overlap) +
            " (prepare it, or move grains apart)");
  }
  return histogram;
}

double packing_fraction(const Particles& grains, Vec3 lo, Vec3 hi) {
  double r_min = std::numeric_limits<double>::max();
  for (double r : grains.radius) r_min = std::min(r_min, r);
  const double h = r_min / 4.0;
  const int n[3] = {std::max(1, int((hi.x - lo.x) / h)), std::max(1, int((hi.y - lo.y) / h)),
                    std::max(1, int((hi.z - lo.z) / h))};
  const double step[3] = {(hi.x - lo.x) / n[0], (hi.y - lo.y) / n[1], (hi.z - lo.z) / n[2]};
  const std::size_t points = std::size_t(n[0]) * std::size_t(n[1]) * std::size_t(n[2]);
  std::vector<unsigned char> inside(points, 0);
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const double c[3] = {grains.x[i], grains.y[i], grains.z[i]};
    const double l[3] = {lo.x, lo.y, lo.z};
    const double r = grains.radius[i];
    int a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = std::max(0, int(std::ceil((c[d] - r - l[d]) / step[d] - 0.5)));
      b[d] = std::min(n[d] - 1, int(std::floor((c[d] + r - l[d]) / step[d] - 0.5)));
    }
    for (int iz = a[2]; iz <= b[2]; ++iz) {
      const double pz = l[2] + (iz + 0.5) * step[2] - c[2];
      for (int iy = a[1]; iy <= b[1]; ++iy) {
        const double py = l[1] + (iy + 0.5) * step[1] - c[1];
        for (int ix = a[0]; ix <= b[0]; ++ix) {
          const double px = l[0] + (ix + 0.5) * step[0] - c[0];
          if (px * px + py * py + pz * pz <= r * r) {
            inside[(std::size_t(iz) * n[1] + iy) * n[0] + ix] = 1;
          }
        }
      }
    }
  }
  std::size_t count = 0;
  for (unsigned char v : inside) count += v;
  return double(count) / double(inside.size());
}

double interior_packing_fraction(const Particles& grains, const Scene& scene) {
  const double d = max_diameter(scene);
  const auto& box = scene.container.size_m;
  const double surface = bed_surface_z(grains);
  const double wx = scene.container.walls_x ? d : 0.0;
  const double wy = scene.container.walls_y ? d : 0.0;
  return packing_fraction(grains, {wx, wy, d}, {box[0] - wx, box[1] - wy, surface - 2.0 * d});
}

PrepareResult prepare_bed(const Scene& scene, Particles grains, int threads) {
  if (!scene.gravity) {
    throw core::InputError(scene.file.string(), "gravity", "absent",
                           "a [gravity] section (beds settle under gravity)");
  }
  EngineOptions options;
  options.dt_s = scene_time_step(scene);
  options.skin_m = scene_skin(scene);
  options.threads = threads;
  Scene settle_scene = scene;
  settle_scene.intruders.clear();
  settle_scene.swimmer.reset();
  Engine engine(settle_scene, std::move(grains), options);
  const auto& g = scene.gravity->acceleration_m_s2;
  const double g_norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  double top = 0.0;
  for (std::size_t i = 0; i < engine.particles().size(); ++i) {
    top = std::max(top, engine.particles().z[i]);
  }
  const double fall_s = g_norm > 0.0 ? std::sqrt(2.0 * top / g_norm) : 0.0;
  const double n = double(engine.particles().size());
  const std::int64_t chunk = 200;
  const std::int64_t max_steps = std::int64_t(std::ceil(scene.bed.max_settle_s / options.dt_s));
  PrepareResult result;
  core::Progress progress("settling", max_steps);
  auto settle = [&](double min_s) {
    const double start = engine.time();
    while (true) {
      engine.run(chunk);
      progress.advance(chunk);
      const double ke = engine.kinetic_energy() / n;
      if (engine.time() - start >= min_s && ke < scene.bed.settle_ke_per_grain_j) return true;
      if (engine.steps() >= max_steps) return false;
    }
  };
  result.settled = settle(fall_s);
  for (int tap = 0; tap < scene.bed.taps && result.settled; ++tap) {
    if (scene.bed.target_packing_fraction > 0.0 &&
        interior_packing_fraction(engine.particles(), scene) >= scene.bed.target_packing_fraction) {
      break;
    }
    auto& p = engine.particles();
    for (std::size_t i = 0; i < p.size(); ++i) p.vz[i] += scene.bed.tap_speed_m_s;
    const double rise = scene.bed.tap_speed_m_s / std::max(g_norm, 1e-12);
    result.settled = settle(2.0 * rise + 0.02);
    ++result.taps_done;
  }
  progress.finish();
  if (!result.settled) {
    core::log().warn("bed did not settle below {} J per grain within max_settle_s = {} s",
                     scene.bed.settle_ke_per_grain_j, scene.bed.max_settle_s);
  }
  result.settle_s = engine.time();
  result.steps = engine.steps();
  result.kinetic_energy_per_grain_j = engine.kinetic_energy() / n;
  result.surface_z_m = bed_surface_z(engine.particles());
  result.packing_fraction = interior_packing_fraction(engine.particles(), scene);
  for (std::size_t w = 0; w < engine.walls().size(); ++w) {
    if (engine.walls()[w].name == "floor")
      result.floor_force_n = -engine.wall_normal_force(int(w)).z;
  }
  for (double m : engine.particles().mass) result.weight_n += m * g_norm;
  OverlapHistogram at_rest;
  engine.add_overlaps(at_rest);
  result.overlap_p99_over_radius = at_rest.p99();
  result.max_overlap_over_radius = at_rest.max();
  Particles out = engine.particles();
  for (auto* v : {&out.vx, &out.vy, &out.vz, &out.wx, &out.wy, &out.wz}) {
    std::fill(v->begin(), v->end(), 0.0);
  }
  result.grains = std::move(out);
  return result;
}

}  // namespace scincus::dem
