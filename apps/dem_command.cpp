// scincus dem prepare|run|calibrate: the granular DEM engine (dem/). Parsing and printing only.
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/bed.hpp"
#include "dem/scene.hpp"
#include "dem/shipped_scenes.hpp"
#include "dem/simulation.hpp"

namespace scincus::apps {
namespace {

struct DemArguments {
  std::string scene, out, bed;
  std::int64_t steps = -1;
  int threads = 0;
  bool json = false;
  std::string angles, depths;
};

std::vector<double> parse_list(const std::string& text, const char* option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (item.empty()) continue;
    try {
      std::size_t used = 0;
      values.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw core::InputError("", option, item, "a comma-separated list of numbers");
    }
  }
  return values;
}

nlohmann::json vec_json(const dem::Vec3& v) {
  return nlohmann::json::array({number_or_null(v.x), number_or_null(v.y), number_or_null(v.z)});
}

void run_prepare(const DemArguments& a) {
  if (a.json) core::Progress::set_enabled_override(0);
  const dem::Scene scene = dem::load_scene_or_shipped(a.scene);
  const auto result = dem::prepare_bed(scene, dem::generate_grains(scene), a.threads);
  dem::write_bed(a.out, result.grains, scene, result.packing_fraction);
  const double area = scene.container.size_m[0] * scene.container.size_m[1];
  if (a.json) {
    print_json({{"particles", result.grains.size()},
                {"steps", result.steps},
                {"settle_s", result.settle_s},
                {"settled", result.settled},
                {"taps", result.taps_done},
                {"kinetic_energy_per_grain_j", result.kinetic_energy_per_grain_j},
                {"packing_fraction", result.packing_fraction},
                {"surface_z_m", result.surface_z_m},
                {"floor_pressure_pa", result.floor_force_n / area},
                {"weight_per_area_pa", result.weight_n / area},
                {"overlap_p99_over_radius", result.overlap_p99_over_radius},
                {"max_overlap_over_radius", result.max_overlap_over_radius},
                {"out", a.out}});
    return;
  }
  std::cout << fmt::format(
      "{} grains settled in {:.3f} s ({} steps{}): packing fraction {:.3f}, surface at {:.4f} m\n"
      "floor pressure {:.1f} Pa, weight per area {:.1f} Pa\n"
      "overlap / radius: 99th percentile {:.4f}, max {:.4f}\nbed written to {}\n",
      result.grains.size(), result.settle_s, result.steps,
      result.settled ? "" : ", NOT below the kinetic-energy threshold", result.packing_fraction,
      result.surface_z_m, result.floor_force_n / area, result.weight_n / area,
      result.overlap_p99_over_radius, result.max_overlap_over_radius, a.out);
}

void run_run(const DemArguments& a) {
  if (a.json) core::Progress::set_enabled_override(0);
  const dem::Scene scene = dem::load_scene_or_shipped(a.scene);
  dem::RunOptions options;
  options.bed = a.bed;
  if (a.steps >= 0) options.steps = a.steps;
  options.threads = a.threads;
  options.checkpoint = a.out + ".checkpoint.h5";
  const auto r = dem::run_scene(scene, options);
  dem::write_run(a.out, scene, r);
  nlohmann::json intruders = nlohmann::json::array();
  for (const auto& i : r.intruders) {
    intruders.push_back({{"name", i.name}, {"mean_force_n", vec_json(i.mean_force_n)}});
  }
  nlohmann::json doc{
      {"particles", r.particles},
      {"steps", r.steps},
      {"dt_s", r.dt_s},
      {"collision_time_s", r.collision_time_s},
      {"wall_s", r.wall_s},
      {"particle_steps_per_s", r.particle_steps_per_s},
      {"effects", r.effects},
      {"max_overlap_over_radius", r.max_overlap_over_radius},
      {"overlap_p99_over_radius", r.overlap_p99_over_radius},
      {"initial_max_overlap_over_radius", r.initial_max_overlap_over_radius},
      {"initial_overlap_p99_over_radius", r.initial_overlap_p99_over_radius},
      {"overlap_p99_within_limit", r.overlap_p99_within_limit},
      {"termination", std::string(core::to_string(r.termination))},
      {"message", r.message},
      {"body_speed_m_s", r.body_speed_m_s},
      {"body_collision_time_s", r.body_collision_time_s ? nlohmann::json(*r.body_collision_time_s)
                                                        : nlohmann::json(nullptr)},
      {"intruders", intruders}};
  if (r.swimmer) {
    doc["swimmer"] = {{"v_x_m_s", number_or_null(r.swimmer->v_x_m_s)},
                      {"eta", number_or_null(r.swimmer->eta)}};
  }
  if (a.json) {
    print_json(doc);
    return;
  }
  std::cout << fmt::format(
      "{} grains, {} steps of {:.3g} s (collision time {:.3g} s) in {:.2f} s: "
      "{:.3g} particle-steps/s\n",
      r.particles, r.steps, r.dt_s, r.collision_time_s, r.wall_s, r.particle_steps_per_s);
  std::string effects;
  for (const auto& e : r.effects) effects += (effects.empty() ? "" : ", ") + e;
  std::cout << "effects: " << effects << "\n";
  std::cout << fmt::format(
      "overlap / radius: 99th percentile {:.4f}{}, max {:.4f} (at rest {:.4f}, max {:.4f})\n",
      r.overlap_p99_over_radius, r.overlap_p99_within_limit ? "" : " ABOVE run.overlap_p99_limit",
      r.max_overlap_over_radius, r.initial_overlap_p99_over_radius,
      r.initial_max_overlap_over_radius);
  for (const auto& i : r.intruders) {
    std::cout << fmt::format("{}: mean force ({:.4g}, {:.4g}, {:.4g}) N\n", i.name,
                             i.mean_force_n.x, i.mean_force_n.y, i.mean_force_n.z);
  }
  if (r.swimmer) {
    std::cout << fmt::format("swimmer: v_x {:.4g} m/s, eta {:.3f}\n", r.swimmer->v_x_m_s,
                             r.swimmer->eta);
  }
  std::cout << "run written to " << a.out << "\n";
}

void run_calibrate(const DemArguments& a) {
  if (a.json) core::Progress::set_enabled_override(0);
  const auto angles = parse_list(a.angles, "--angles-deg");
  const auto depths = parse_list(a.depths, "--depths-m");
  const dem::Scene scene = dem::load_scene_or_shipped(a.scene);
  dem::RunOptions options;
  options.bed = a.bed;
  options.threads = a.threads;
  const auto result = dem::calibrate(scene, angles, depths, options);
  dem::write_drag_table(a.out, result);
  if (a.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : result.rows) {
      rows.push_back({{"psi_deg", r.psi_deg},
                      {"depth_m", r.depth_m},
                      {"f_perp", number_or_null(r.f_perp)},
                      {"f_par", number_or_null(r.f_par)},
                      {"f_perp_n", number_or_null(r.f_perp_n)},
                      {"f_par_n", number_or_null(r.f_par_n)}});
    }
    print_json({{"rows", rows},
                {"area_m2", result.area_m2},
                {"runs", result.runs},
                {"wall_s", result.wall_s},
                {"out", a.out}});
    return;
  }
  std::cout << "psi_deg  depth_m   f_perp(N/m^2)  f_par(N/m^2)\n";
  for (const auto& r : result.rows) {
    std::cout << fmt::format("{:7.1f}  {:7.4f}  {:13.5g}  {:12.5g}\n", r.psi_deg, r.depth_m,
                             r.f_perp, r.f_par);
  }
  std::cout << "drag table written to " << a.out << "\n";
}

}  // namespace

void add_dem_command(CLI::App& app) {
  auto* dem = app.add_subcommand("dem", "Granular DEM: prepare beds, run scenes, calibrate RFT");
  dem->require_subcommand(1);

  auto prepare_args = std::make_shared<DemArguments>();
  auto* prepare = dem->add_subcommand("prepare", "Insert, settle (and tap) a bed; save it");
  prepare
      ->add_option("scene", prepare_args->scene,
                   "Scene file (TOML) or shipped scene (sandfish_reduced)")
      ->required();
  prepare->add_option("--out", prepare_args->out, "Bed file to write (HDF5)")->required();
  prepare->add_option("--threads", prepare_args->threads, "OpenMP threads (default: all)");
  prepare->add_flag("--json", prepare_args->json, "Print the result as JSON");
  prepare->callback([prepare_args] { run_prepare(*prepare_args); });

  auto run_args = std::make_shared<DemArguments>();
  auto* run = dem->add_subcommand("run", "Run a scene; write the run file (HDF5)");
  run->add_option("scene", run_args->scene, "Scene file (TOML) or shipped scene (sandfish_reduced)")
      ->required();
  run->add_option("--bed", run_args->bed, "Prepared bed file (overrides the scene's bed)");
  run->add_option("--out", run_args->out, "Run file to write (HDF5)")->required();
  run->add_option("--threads", run_args->threads, "OpenMP threads (default: scene or all)");
  run->add_option("--steps", run_args->steps, "Number of steps (default: run.duration_s / dt)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--json", run_args->json, "Print the result as JSON");
  run->callback([run_args] { run_run(*run_args); });

  auto cal_args = std::make_shared<DemArguments>();
  auto* cal = dem->add_subcommand("calibrate", "Rod drags at angles (and depths): RFT drag table");
  cal->add_option("scene", cal_args->scene, "Scene file with one [[intruder]] rod")->required();
  cal->add_option("--angles-deg", cal_args->angles, "Angles psi, comma-separated (deg)")
      ->required();
  cal->add_option("--depths-m", cal_args->depths, "Depths, comma-separated (m; default: scene's)");
  cal->add_option("--bed", cal_args->bed, "Prepared bed file (overrides the scene's bed)");
  cal->add_option("--out", cal_args->out, "Drag table to write (CSV)")->required();
  cal->add_option("--threads", cal_args->threads, "OpenMP threads");
  cal->add_flag("--json", cal_args->json, "Print the table as JSON");
  cal->callback([cal_args] { run_calibrate(*cal_args); });
}

}  // namespace scincus::apps
