#pragma once
// Running a scene: grains from the bed (prepared when generated), intruders placed, the engine
// assembled from the declared effects, the run stepped with a progress bar, and the results and
// settings written to an HDF5 run file. And `calibrate`: rod drags at a list of angles (and
// depths) averaged over the steady state, into the drag table `scincus rft fit-forcelaw` reads.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "core/termination.hpp"
#include "dem/bed.hpp"
#include "dem/engine.hpp"

namespace scincus::dem {

struct RunOptions {
  std::filesystem::path bed;          // overrides the scene's bed (a prepared bed file)
  std::optional<std::int64_t> steps;  // overrides run.duration_s
  int threads = 0;                    // overrides run.threads when > 0
  std::filesystem::path checkpoint;   // written when the run blows up (empty: none)
};

struct IntruderSummary {
  std::string name;
  Vec3 mean_force_n;  // grain force on the rod, mean over the second half of the run
  double psi_deg = 0.0;
  double area_m2 = 0.0;
  Vec3 axis;
  std::vector<double> times_s;
  std::vector<Vec3> forces_n;
};

struct SwimmerSummary {
  double v_x_m_s = 0.0;  // mean forward speed after the ramp and one cycle
  double eta = 0.0;      // v_x / v_w
  double wave_speed_m_s = 0.0;
  double lambda_m = 0.0;
  std::vector<double> times_s, x_m, y_m, heading_rad;
  std::vector<double> z_m;  // centre-of-mass height (constant unless free_depth)
  core::Field torque;       // joint torques over (s, t), core::kTorqueSign
};

struct RunResult {
  int particles = 0;
  int removed_for_intruders = 0;
  std::int64_t steps = 0;
  double dt_s = 0.0;
  double collision_time_s = 0.0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;
  std::vector<std::string> effects;
  // Contact overlaps δ/r (grain pairs, walls, bodies; dem/overlap.hpp) pooled over the samples
  // taken every 100 steps, and at rest (the loaded bed, before the bodies are placed).
  double max_overlap_over_radius = 0.0;
  double overlap_p99_over_radius = 0.0;
  double initial_max_overlap_over_radius = 0.0;
  double initial_overlap_p99_over_radius = 0.0;
  bool overlap_p99_within_limit = true;  // run p99 ≤ run.overlap_p99_limit (else flagged)
  // converged: the run reached its duration with its contacts resolved (p99 within the limit);
  // poor_fit: it ran, but p99 overlap exceeded run.overlap_p99_limit, so forces and speeds carry
  // the error of unresolved contacts (message: by how much). core/termination.hpp.
  core::Termination termination = core::Termination::converged;
  std::string message;
  std::optional<double> body_collision_time_s;  // grain–body collision time (intruders only)
  double body_speed_m_s = 0.0;                  // largest body surface speed (scene_body_speed)
  double surface_z_m = 0.0;
  std::int64_t neighbour_builds = 0;
  std::size_t memory_bytes = 0;
  std::vector<IntruderSummary> intruders;
  std::optional<SwimmerSummary> swimmer;
  Particles final_grains;
};

// The grains a run starts from: the bed file (options or scene), or generated and prepared.
Particles load_grains(const Scene& scene, const std::filesystem::path& bed_override,
                      int threads = 0);

RunResult run_scene(const Scene& scene, const RunOptions& options = {});
RunResult run_scene_on(const Scene& scene, Particles grains, const RunOptions& options = {});
void write_run(const std::filesystem::path& path, const Scene& scene, const RunResult& result);

struct DragRow {
  double psi_deg = 0.0;
  double depth_m = 0.0;
  double f_perp = 0.0;  // N/m², per area length × height, positive opposing the motion
  double f_par = 0.0;
  double f_perp_n = 0.0, f_par_n = 0.0;  // N
  double lift_n = 0.0;
};
struct CalibrateResult {
  std::vector<DragRow> rows;
  double area_m2 = 0.0;
  int runs = 0;
  double wall_s = 0.0;
};
// Splits the grain force on the rod into components normal and parallel to its axis, each positive
// when it opposes the motion (+x).
DragRow drag_components(const IntruderSummary& rod, double depth_m);
CalibrateResult calibrate(const Scene& scene, const std::vector<double>& angles_deg,
                          const std::vector<double>& depths_m, const RunOptions& options = {});
// CSV with a `# units:` line and header psi_deg,f_perp,f_par,depth_m.
void write_drag_table(const std::filesystem::path& path, const CalibrateResult& result);

}  // namespace scincus::dem
