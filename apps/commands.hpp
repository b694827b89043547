#pragma once
// One function per subcommand, each in its own file; main.cpp lists them in order.
#include <CLI/CLI.hpp>

namespace scincus::apps {

void add_info_command(CLI::App& app);
void add_synth_xray_command(CLI::App& app);  // scincus synth xray (tracking)
void add_track_command(CLI::App& app);
void add_wave_command(CLI::App& app);  // scincus wave (tracking)
void add_synth_emg_command(CLI::App& app);  // scincus synth emg (emg)
void add_emg_command(CLI::App& app);
void add_rft_command(CLI::App& app);  // scincus rft, rft sweep, rft fit-forcelaw (rft_model)
void add_dem_command(CLI::App& app);  // scincus dem prepare|run|calibrate (dem)

void add_dem_lammps_command(CLI::App& app);  // dem export-lammps / import-lammps; after add_dem_command

void add_synth_trial_command(CLI::App& app);  // scincus synth trial (neuromech: video + phased EMG)
void add_analyze_command(CLI::App& app);  // scincus analyze (neuromech, report)
void add_batch_command(CLI::App& app);  // scincus batch (neuromech, report)
void add_bench_command(CLI::App& app);  // scincus bench accuracy (every module's sweep, report)

}  // namespace scincus::apps
