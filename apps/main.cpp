// The scincus command line: parsing and wiring only. Each subcommand lives in its own file.
#include <iostream>

#include <CLI/CLI.hpp>

#include "apps/commands.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/hdf5_file.hpp"
#include "core/log.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  using namespace scincus;
  core::set_command_line(argc, argv);
  core::install_interrupt_cleanup();

  CLI::App app{
      "scincus: neuromechanics of sand-swimming. Turns x-ray video and EMG of an undulating animal\n"
      "into kinematics, muscle bursts and mechanical predictions, and compares their timing."};
  app.set_version_flag("--version", std::string("scincus ") + core::kVersion);
  app.require_subcommand(1);
  int verbosity = 1;
  app.add_option("-v,--verbosity", verbosity, "0 warnings only, 1 info (default), 2 debug")
      ->check(CLI::Range(0, 2));
  app.parse_complete_callback([&] { core::set_verbosity(verbosity); });

  apps::add_info_command(app);
  apps::add_synth_xray_command(app);
  apps::add_track_command(app);
  apps::add_wave_command(app);
  apps::add_synth_emg_command(app);
  apps::add_emg_command(app);
  apps::add_rft_command(app);
  apps::add_dem_command(app);
  apps::add_dem_lammps_command(app);  // adds export-lammps/import-lammps under dem
  apps::add_synth_trial_command(app);
  apps::add_analyze_command(app);
  apps::add_batch_command(app);
  apps::add_bench_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const core::InputError& error) {
    std::cerr << "scincus: error: " << error.what() << "\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "scincus: internal error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
