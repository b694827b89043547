#pragma once
// Beds: generating grains (random non-overlapping insertion), preparing a packed bed (settling
// under gravity, optional tapping), and reading/writing bed files.
#include <filesystem>
#include <string>

#include "dem/engine.hpp"

namespace scincus::dem {

// Collision time of the scene's stiffest, lightest pair at its expected speed, and the time step
// (dt_fraction of it). Grain–wall and grain–body pairs have a larger effective mass, so grain pairs
// decide.
double scene_collision_time(const Scene& scene);
double scene_time_step(const Scene& scene);
double scene_skin(const Scene& scene);

// Random sequential insertion of bed.count grains (species drawn by number fraction with the seed)
// into a column over the box footprint, packed at bed.insert_packing_fraction.
Particles generate_grains(const Scene& scene);

// Reads x, y, z, r (m) from an HDF5 bed file (/bed/particles, N × 4) or a CSV with header x,y,z,r;
// each radius is matched to a declared species (within 2 %). InputError naming the file and row.
Particles read_bed(const std::filesystem::path& path, const Scene& scene);
// Writes a bed file atomically (HDF5 /bed/particles N × 4, m; attributes: packing_fraction,
// surface_z_m, species diameters).
void write_bed(const std::filesystem::path& path, const Particles& grains, const Scene& scene,
               double packing_fraction);

// Initial overlaps above 1 % of a radius are refused (InputError with the count and the maximum).
void check_initial_overlaps(const Particles& grains, const Scene& scene, const std::string& source);

struct PrepareResult {
  Particles grains;
  double settle_s = 0.0;
  std::int64_t steps = 0;
  double kinetic_energy_per_grain_j = 0.0;
  double packing_fraction = 0.0;  // in the interior (away from walls, floor and surface)
  double surface_z_m = 0.0;
  double floor_force_n = 0.0;  // normal force on the floor at the end
  double weight_n = 0.0;
  int taps_done = 0;
  bool settled = false;
};
// Settles grains under the scene's gravity until the mean kinetic energy per grain is below the
// threshold (after at least one fall time), then taps.
PrepareResult prepare_bed(const Scene& scene, Particles grains, int threads = 0);

// Packing fraction in the box [lo, hi] by point sampling on a regular grid (spacing d_min/8).
double packing_fraction(const Particles& grains, Vec3 lo, Vec3 hi);
// The interior region used by prepare: one max diameter from the side walls and floor, two below
// the surface.
double interior_packing_fraction(const Particles& grains, const Scene& scene);

}  // namespace scincus::dem
