#include "dem/simulation.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/progress.hpp"
#include "core/settings.hpp"
#include "core/trial_file.hpp"
#include "dem/effect_registry.hpp"
#include "dem/intruders.hpp"
#include "dem/recorders.hpp"

namespace scincus::dem {

Particles load_grains(const Scene& scene, const std::filesystem::path& bed_override, int threads) {
  if (!bed_override.empty()) return read_bed(bed_override, scene);
  if (scene.bed.source == BedSource::file) {
    std::filesystem::path path = scene.bed.file;
    if (path.is_relative()) path = scene.file.parent_path() / path;
    return read_bed(path, scene);
  }
  core::log().info("preparing a bed of {} grains (no bed file given)", scene.bed.count);
  return prepare_bed(scene, generate_grains(scene), threads).grains;
}

RunResult run_scene(const Scene& scene, const RunOptions& options) {
  const int threads = options.threads > 0 ? options.threads : scene.run.threads;
  return run_scene_on(scene, load_grains(scene, options.bed, threads), options);
}

RunResult run_scene_on(const Scene& scene, Particles grains, const RunOptions& options) {
  RunResult result;
  const std::string source = options.bed.empty() ? scene.file.string() : options.bed.string();
  const OverlapHistogram at_rest = check_initial_overlaps(grains, scene, source);
  result.initial_max_overlap_over_radius = at_rest.max();
  result.initial_overlap_p99_over_radius = at_rest.p99();
  const SetupContext setup = setup_context(scene, grains);
  result.surface_z_m = setup.bed_surface_z_m;
  const auto boxes = initial_intruder_boxes(scene, setup.bed_surface_z_m);
  result.removed_for_intruders = remove_overlapping(grains, boxes);

  EngineOptions engine_options;
  engine_options.dt_s = scene_time_step(scene);
  engine_options.skin_m = scene_skin(scene);
  engine_options.threads = options.threads > 0 ? options.threads : scene.run.threads;
  Engine engine(scene, std::move(grains), engine_options);
  assemble_run_effects(scene, engine, setup);

  result.particles = int(engine.particles().size());
  result.dt_s = engine.dt();
  result.collision_time_s = scene_collision_time(scene);
  result.body_collision_time_s = scene_body_collision_time(scene);
  result.body_speed_m_s = scene_body_speed(scene);
  result.effects = engine.effects();
  const std::int64_t steps = options.steps
                                 ? *options.steps
                                 : std::int64_t(std::llround(scene.run.duration_s / engine.dt()));
  core::Progress progress("dem run", steps);
  OverlapHistogram overlaps;
  const auto start = std::chrono::steady_clock::now();
  try {
    std::int64_t done = 0;
    while (done < steps) {
      const std::int64_t chunk = std::min<std::int64_t>(100, steps - done);
      engine.run(chunk);
      done += chunk;
      progress.advance(chunk);
      engine.add_overlaps(overlaps);
    }
  } catch (const BlowUp& error) {
    std::string where = "no checkpoint written";
    if (!options.checkpoint.empty()) {
      write_bed(options.checkpoint, engine.particles(), scene, 0.0);
      where = "checkpoint written to " + options.checkpoint.string();
    }
    throw core::SolveError(scene.file.string(), "run", error.what(),
                           "a stable run (lower run.dt_fraction or check the contact "
                           "coefficients); " +
                               where);
  }
  progress.finish();
  result.max_overlap_over_radius = overlaps.max();
  result.overlap_p99_over_radius = overlaps.p99();
  result.overlap_p99_within_limit = result.overlap_p99_over_radius <= scene.run.overlap_p99_limit;
  if (!result.overlap_p99_within_limit) {
    result.termination = core::Termination::poor_fit;
    result.message = fmt::format(
        "the 99th percentile of contact overlap during the run is {:.4f} of a radius, above "
        "run.overlap_p99_limit = {:.4f} (largest {:.4f}); lower run.dt_fraction or check the "
        "contact coefficients",
        result.overlap_p99_over_radius, scene.run.overlap_p99_limit,
        result.max_overlap_over_radius);
    core::log().warn("{}: {}", scene.file.string(), result.message);
  } else {
    result.message =
        fmt::format("{} steps; 99th-percentile overlap {:.4f} of a radius (limit {:.4f})", steps,
                    result.overlap_p99_over_radius, scene.run.overlap_p99_limit);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.steps = steps;
  result.particle_steps_per_s =
      result.wall_s > 0.0 ? double(result.particles) * double(steps) / result.wall_s : 0.0;
  result.neighbour_builds = engine.neighbour_builds();
  result.memory_bytes = engine.memory_bytes();
  const double duration = double(steps) * engine.dt();
  for (const RodRecord* rod : rod_records(engine)) {
    IntruderSummary s;
    s.name = rod->name;
    s.mean_force_n = rod->mean_force(0.5 * duration);
    s.psi_deg = rod->psi_deg;
    s.area_m2 = rod->area_m2;
    s.axis = rod->axis;
    s.times_s = rod->times_s;
    s.forces_n = rod->forces_n;
    result.intruders.push_back(std::move(s));
  }
  if (const SwimmerRecord* sw = swimmer_record(engine)) {
    SwimmerSummary s;
    s.v_x_m_s = sw->forward_speed(std::min(sw->settle_s, 0.5 * duration));
    s.wave_speed_m_s = sw->wave_speed_m_s;
    s.eta = s.v_x_m_s / sw->wave_speed_m_s;
    s.lambda_m = sw->lambda_m;
    s.times_s = sw->times_s;
    s.x_m = sw->x_m;
    s.y_m = sw->y_m;
    s.heading_rad = sw->heading_rad;
    s.z_m = sw->z_m;
    s.torque = sw->torque;
    result.swimmer = std::move(s);
  }
  result.final_grains = engine.particles();
  return result;
}

void write_run(const std::filesystem::path& path, const Scene& scene, const RunResult& r) {
  core::TrialOutput out(path, /*keep_existing=*/false);
  auto& h5 = out.file();
  h5.ensure_group("/dem");
  h5.write_attribute("/dem", "particles", std::int64_t(r.particles));
  h5.write_attribute("/dem", "steps", r.steps);
  h5.write_attribute("/dem", "dt_s", r.dt_s);
  h5.write_attribute("/dem", "collision_time_s", r.collision_time_s);
  h5.write_attribute("/dem", "wall_s", r.wall_s);
  h5.write_attribute("/dem", "particle_steps_per_s", r.particle_steps_per_s);
  h5.write_attribute("/dem", "max_overlap_over_radius", r.max_overlap_over_radius);
  h5.write_attribute("/dem", "overlap_p99_over_radius", r.overlap_p99_over_radius);
  h5.write_attribute("/dem", "initial_max_overlap_over_radius", r.initial_max_overlap_over_radius);
  h5.write_attribute("/dem", "initial_overlap_p99_over_radius", r.initial_overlap_p99_over_radius);
  h5.write_attribute("/dem", "overlap_p99_within_limit",
                     std::int64_t(r.overlap_p99_within_limit ? 1 : 0));
  h5.write_attribute("/dem", "termination", std::string(core::to_string(r.termination)));
  h5.write_attribute("/dem", "message", r.message);
  h5.write_attribute("/dem", "body_speed_m_s", r.body_speed_m_s);
  if (r.body_collision_time_s) {
    h5.write_attribute("/dem", "body_collision_time_s", *r.body_collision_time_s);
  }
  h5.write_attribute("/dem", "surface_z_m", r.surface_z_m);
  h5.write_strings("/dem/effects", r.effects);
  core::write_settings(h5, "/dem/settings/container", scene.container);
  for (const auto& s : scene.species)
    core::write_settings(h5, "/dem/settings/species/" + s.name, s);
  core::write_settings(h5, "/dem/settings/contact", scene.contact);
  if (scene.gravity) core::write_settings(h5, "/dem/settings/gravity", *scene.gravity);
  core::write_settings(h5, "/dem/settings/bed", scene.bed);
  for (const auto& i : scene.intruders)
    core::write_settings(h5, "/dem/settings/intruder/" + i.name, i);
  if (scene.swimmer) core::write_settings(h5, "/dem/settings/swimmer", *scene.swimmer);
  core::write_settings(h5, "/dem/settings/recorders", scene.recorders);
  core::write_settings(h5, "/dem/settings/run", scene.run);
  for (const auto& i : r.intruders) {
    const std::string g = "/dem/intruders/" + i.name;
    h5.ensure_group(g);
    core::write_vector(h5, g + "/times_s", i.times_s, "s");
    core::RowMatrix f(Eigen::Index(i.forces_n.size()), 3);
    for (std::size_t k = 0; k < i.forces_n.size(); ++k) {
      f(Eigen::Index(k), 0) = i.forces_n[k].x;
      f(Eigen::Index(k), 1) = i.forces_n[k].y;
      f(Eigen::Index(k), 2) = i.forces_n[k].z;
    }
    core::write_matrix(h5, g + "/forces_n", f, "N");
    core::write_vector(h5, g + "/mean_force_n",
                       {i.mean_force_n.x, i.mean_force_n.y, i.mean_force_n.z}, "N");
  }
  if (r.swimmer) {
    const auto& s = *r.swimmer;
    h5.ensure_group("/dem/swimmer");
    h5.write_attribute("/dem/swimmer", "v_x_m_s", s.v_x_m_s);
    h5.write_attribute("/dem/swimmer", "eta", s.eta);
    h5.write_attribute("/dem/swimmer", "wave_speed_m_s", s.wave_speed_m_s);
    core::write_vector(h5, "/dem/swimmer/times_s", s.times_s, "s");
    core::write_vector(h5, "/dem/swimmer/x_m", s.x_m, "m");
    core::write_vector(h5, "/dem/swimmer/y_m", s.y_m, "m");
    core::write_vector(h5, "/dem/swimmer/z_m", s.z_m, "m");
    core::write_vector(h5, "/dem/swimmer/heading_rad", s.heading_rad, "rad");
    h5.ensure_group("/model/dem");
    core::write_field(h5, "/model/dem", s.torque);
  }
  // Final state, in grain id order.
  const Particles& p = r.final_grains;
  std::vector<int> order(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) order[i] = int(i);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return p.id[std::size_t(a)] < p.id[std::size_t(b)]; });
  core::RowMatrix state(Eigen::Index(p.size()), 7);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t i = std::size_t(order[n]);
    const double row[7] = {p.x[i], p.y[i], p.z[i], p.radius[i], p.vx[i], p.vy[i], p.vz[i]};
    for (int c = 0; c < 7; ++c) state(Eigen::Index(n), c) = row[c];
  }
  core::write_matrix(h5, "/dem/final/particles", state, "m, m/s");
  h5.write_attribute("/dem/final/particles", "columns", std::string("x,y,z,r,vx,vy,vz"));
  out.commit();
}

DragRow drag_components(const IntruderSummary& rod, double depth_m) {
  DragRow row;
  row.psi_deg = rod.psi_deg;
  row.depth_m = depth_m;
  const Vec3 a = rod.axis;
  // Unit vector normal to the axis in the horizontal plane, on the side of the velocity (+x).
  Vec3 n{1.0 - a.x * a.x, -a.x * a.y, 0.0};
  const double nn = norm(n);
  n = nn > 1e-12 ? (1.0 / nn) * n : Vec3{0.0, -1.0, 0.0};
  const double sign_a = a.x >= 0.0 ? 1.0 : -1.0;
  row.f_par_n = -sign_a * dot(rod.mean_force_n, a);
  row.f_perp_n = -dot(rod.mean_force_n, n);
  row.lift_n = rod.mean_force_n.z;
  row.f_par = row.f_par_n / rod.area_m2;
  row.f_perp = row.f_perp_n / rod.area_m2;
  return row;
}

CalibrateResult calibrate(const Scene& scene, const std::vector<double>& angles_deg,
                          const std::vector<double>& depths_m, const RunOptions& options) {
  if (scene.intruders.size() != 1) {
    throw core::InputError(scene.file.string(), "intruder",
                           std::to_string(scene.intruders.size()) + " rods",
                           "exactly one [[intruder]] rod to calibrate with");
  }
  if (angles_deg.empty()) throw core::InputError("", "--angles-deg", "", "at least one angle");
  for (double a : angles_deg) {
    if (!(a >= 0.0 && a <= 90.0)) {
      throw core::InputError("", "--angles-deg", core::format_value(a), "angles in [0, 90]");
    }
  }
  std::vector<double> depths = depths_m;
  if (depths.empty()) depths.push_back(scene.intruders[0].depth_m);
  for (double d : depths) {
    if (!(d > 0.0)) throw core::InputError("", "--depths-m", core::format_value(d), "depths > 0");
  }
  const int threads = options.threads > 0 ? options.threads : scene.run.threads;
  // Every configuration is checked before any simulation runs.
  const Particles grains = load_grains(scene, options.bed, threads);
  const double surface = bed_surface_z(grains);
  for (double d : depths) {
    for (double a : angles_deg) {
      Scene s = scene;
      s.intruders[0].depth_m = d;
      s.intruders[0].psi_deg = a;
      initial_intruder_boxes(s, surface);
    }
  }
  CalibrateResult result;
  const auto start = std::chrono::steady_clock::now();
  for (double d : depths) {
    for (double a : angles_deg) {
      Scene s = scene;
      s.intruders[0].depth_m = d;
      s.intruders[0].psi_deg = a;
      RunOptions run_options = options;
      run_options.bed.clear();
      const RunResult run = run_scene_on(s, grains, run_options);
      const DragRow row = drag_components(run.intruders.at(0), d);
      result.area_m2 = run.intruders[0].area_m2;
      core::log().info("psi {:5.1f} deg, depth {:.4f} m: F_perp {:.4g} N, F_par {:.4g} N", a, d,
                       row.f_perp_n, row.f_par_n);
      result.rows.push_back(row);
      ++result.runs;
    }
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void write_drag_table(const std::filesystem::path& path, const CalibrateResult& result) {
  std::ostringstream out;
  out << fmt::format(
      "# units: psi_deg deg, f_perp N/m^2, f_par N/m^2, depth_m m (force per rod area "
      "length x height = {:.6g} m^2; DEM rod drag, scincus dem calibrate)\n",
      result.area_m2);
  out << "psi_deg,f_perp,f_par,depth_m\n";
  for (const auto& r : result.rows) {
    out << fmt::format("{:.6g},{:.10g},{:.10g},{:.6g}\n", r.psi_deg, r.f_perp, r.f_par, r.depth_m);
  }
  core::write_text_file(path, out.str());
}

}  // namespace scincus::dem
