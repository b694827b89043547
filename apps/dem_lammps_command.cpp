// scincus dem export-lammps SCENE.toml [--bed BED.h5] --out DIR: a LAMMPS deck for the scene.
// scincus dem import-lammps DIR --out RUN.h5|DRAG.csv: LAMMPS's outputs back into scincus files.
// Both hang under the `dem` subcommand (added by add_dem_command, which main.cpp calls first).
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "apps/cli_support.hpp"
#include "apps/commands.hpp"

#include "core/atomic_output.hpp"
#include "dem/lammps_export.hpp"
#include "dem/lammps_import.hpp"
#include "dem/simulation.hpp"

namespace scincus::apps {

namespace {

struct ExportArguments {
  std::string scene;
  std::string bed;
  std::string out;
  std::int64_t steps = 0;
  int threads = 0;
  bool json = false;
};

struct ImportArguments {
  std::string dir;
  std::string out;
  bool json = false;
};

void run_export(const ExportArguments& args) {
  dem::LammpsExportOptions options;
  if (args.steps > 0) options.steps = args.steps;
  const dem::LammpsDeck deck =
      dem::export_lammps_deck(args.scene, args.bed, args.out, options, args.threads);
  if (args.json) {
    nlohmann::json rods = nlohmann::json::array();
    for (const auto& r : deck.rods) rods.push_back({{"name", r.name}, {"file", r.file}});
    print_json({{"out", args.out},
                {"grains", deck.grains},
                {"removed_for_intruders", deck.removed_for_intruders},
                {"dt_s", deck.dt_s},
                {"steps", deck.steps},
                {"record_every", deck.record_every},
                {"rods", rods},
                {"notes", deck.notes}});
    return;
  }
  std::cout << fmt::format(
      "wrote {}/in.scincus and data.bed: {} grains ({} removed for intruders), "
      "dt = {:.6g} s, {} steps\n",
      args.out, deck.grains, deck.removed_for_intruders, deck.dt_s, deck.steps);
  std::cout << fmt::format(
      "run: cd {} && lmp -in in.scincus   (or mpirun -np N lmp -in in.scincus)\n", args.out);
  std::cout << fmt::format("then: scincus dem import-lammps {} --out drag.csv\n", args.out);
}

void run_import(const ImportArguments& args) {
  const dem::LammpsRun run = dem::read_lammps_run(args.dir);
  dem::write_lammps_import(run, args.out);
  const double duration = double(run.result.steps) * run.result.dt_s;
  nlohmann::json rods = nlohmann::json::array();
  for (const auto& rod : run.result.intruders) {
    std::vector<double> fx;
    for (const auto& f : rod.forces_n) fx.push_back(f.x);
    const dem::SeriesMean m = dem::block_mean(rod.times_s, fx, 0.5 * duration);
    if (args.json) {
      rods.push_back(
          {{"name", rod.name},
           {"samples", rod.times_s.size()},
           {"mean_force_n", {rod.mean_force_n.x, rod.mean_force_n.y, rod.mean_force_n.z}},
           {"mean_fx_standard_error_n", number_or_null(m.standard_error)}});
    } else {
      std::cout << fmt::format(
          "rod {}: {} samples, mean force over the second half ({:.6g}, {:.6g}, {:.6g}) N, "
          "F_x standard error {:.3g} N ({} blocks)\n",
          rod.name, rod.times_s.size(), rod.mean_force_n.x, rod.mean_force_n.y, rod.mean_force_n.z,
          m.standard_error, m.blocks);
    }
  }
  if (args.json) {
    print_json({{"out", args.out}, {"lammps", run.lammps_version}, {"rods", rods}});
  } else {
    std::cout << "wrote " << args.out << "\n";
  }
}

}  // namespace

void add_dem_lammps_command(CLI::App& app) {
  CLI::App* dem = nullptr;
  try {
    dem = app.get_subcommand("dem");
  } catch (const CLI::OptionNotFound&) {
    dem = app.add_subcommand("dem", "discrete element method: grains, rods and swimmers");
  }
  auto ex = std::make_shared<ExportArguments>();
  auto* e = dem->add_subcommand(
      "export-lammps",
      "write a LAMMPS deck (in.scincus + data.bed) for the scene: species as atom types with the "
      "exact per-pair Hertz coefficients, walls, gravity, rods as moving walls, the rod force "
      "output; runs with `lmp -in in.scincus` or `mpirun -np N lmp -in in.scincus`");
  e->add_option("scene", ex->scene, "scene TOML")->required()->check(CLI::ExistingFile);
  e->add_option("--bed", ex->bed, "prepared bed file (HDF5 /bed/particles or CSV x,y,z,r)")
      ->check(CLI::ExistingFile);
  e->add_option("--out", ex->out, "output folder")->required();
  e->add_option("--steps", ex->steps, "steps to run (default: run.duration_s / dt)")
      ->check(CLI::PositiveNumber);
  e->add_option("--threads", ex->threads, "threads for preparing a generated bed (0: default)");
  e->add_flag("--json", ex->json, "print the summary as JSON");
  e->callback([ex] { run_export(*ex); });

  auto im = std::make_shared<ImportArguments>();
  auto* i = dem->add_subcommand(
      "import-lammps",
      "read a LAMMPS run of an exported deck back: a run file (.h5, as `scincus dem run` writes) "
      "or a drag table (.csv, psi_deg,f_perp,f_par,depth_m, for `scincus rft fit-forcelaw`)");
  i->add_option("dir", im->dir, "folder of the exported deck, after lmp ran there")
      ->required()
      ->check(CLI::ExistingDirectory);
  i->add_option("--out", im->out, "RUN.h5 or DRAG.csv")->required();
  i->add_flag("--json", im->json, "print the summary as JSON");
  i->callback([im] { run_import(*im); });
}

}  // namespace scincus::apps
