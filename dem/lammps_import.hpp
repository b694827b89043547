#pragma once
// Reading a LAMMPS run of an exported deck (dem/lammps_export.hpp) back into scincus: the rod force
// series written by the deck's fix ave/time, as the same RunResult `scincus dem run` writes (so the
// run file has the same layout) and as the drag table `scincus rft fit-forcelaw` reads.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/scene.hpp"
#include "dem/simulation.hpp"

namespace scincus::dem {

// A mean over a time series with its standard error from block averages (the samples of a drag are
// correlated over a grain-passage time, so the naive σ/√n would be too small).
struct SeriesMean {
  double mean = 0.0;
  double standard_error = 0.0;
  int samples = 0;
  int blocks = 0;
};
// Mean of values[i] over times_s[i] ≥ from_s, error from `blocks` equal consecutive blocks.
SeriesMean block_mean(const std::vector<double>& times_s, const std::vector<double>& values,
                      double from_s, int blocks = 10);

// Mean of a − b over t ≥ from_s, paired by time: both series are averaged over the same `blocks`
// equal windows of time and the error comes from the spread of the per-window differences, so a
// trend the two runs share (the drag rising as the rod nears the far wall) is not counted as
// noise, as it is in the error of each block_mean. The series may be sampled at different times.
SeriesMean paired_block_difference(const std::vector<double>& times_a, const std::vector<double>& a,
                                   const std::vector<double>& times_b, const std::vector<double>& b,
                                   double from_s, int blocks = 10);

struct LammpsRun {
  Scene scene;       // the exported scene (DIR/scene.toml)
  RunResult result;  // intruders (forces, mean over the second half), dt, steps, particles
  std::string lammps_version;  // from DIR/log.lammps when present
};

// Reads DIR/scincus_lammps.toml, DIR/scene.toml and each rod's force file. InputError naming the
// file and line for a missing or malformed file, or a run that wrote no samples.
LammpsRun read_lammps_run(const std::filesystem::path& dir);

// Parses one fix ave/time file ("# ..." comment lines, then "step value value value" rows) into
// times (step · dt) and forces.
void read_ave_time_file(const std::filesystem::path& path, double dt_s,
                        std::vector<double>& times_s, std::vector<Vec3>& forces_n);

// Writes the run: an HDF5 run file (out ends in .h5) with the layout of `scincus dem run`, or the
// drag table (out ends in .csv, one row per rod). InputError for any other extension.
void write_lammps_import(const LammpsRun& run, const std::filesystem::path& out);

}  // namespace scincus::dem
