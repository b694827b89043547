#pragma once
// A DEM scene: everything a run simulates, loaded from TOML. The scene is the single source of
// truth: a section it does not declare (gravity, a wall, an intruder, a recorder) is neither
// computed nor paid for. Each section lists its fields once in visit(); TOML loading, the --json
// echo and the HDF5 "settings used" attributes all go through it.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace scincus::dem {

enum class NormalModel { hertz, linear };
enum class TangentialModel { none, coulomb, cundall };
enum class BedSource { generate, file };
enum class WaveForm { sandfish, robot };

std::string_view to_string(NormalModel m);
bool parse(std::string_view text, NormalModel& m);
std::string_view to_string(TangentialModel m);
bool parse(std::string_view text, TangentialModel& m);
std::string_view to_string(BedSource m);
bool parse(std::string_view text, BedSource& m);
std::string_view to_string(WaveForm m);
bool parse(std::string_view text, WaveForm& m);

// [container]: an axis-aligned box [0, Lx] × [0, Ly] × [0, Lz]; each wall is a plane effect.
struct ContainerSettings {
  std::vector<double> size_m{0.10, 0.05, 0.10};
  bool floor = true;
  bool ceiling = false;
  bool walls_x = true;  // the planes x = 0 and x = Lx
  bool walls_y = true;  // the planes y = 0 and y = Ly
  double wall_mu = 0.1;
  template <class V>
  void visit(V& v) {
    v("size_m", size_m, "box size Lx, Ly, Lz (m)");
    v("floor", floor, "wall at z = 0");
    v("ceiling", ceiling, "wall at z = Lz");
    v("walls_x", walls_x, "walls at x = 0 and x = Lx");
    v("walls_y", walls_y, "walls at y = 0 and y = Ly");
    v("wall_mu", wall_mu, "grain-wall Coulomb coefficient");
  }
};

// [[species]]: a grain type. The diameter mix is by number. For normal = "linear", k is in N/m and
// g_n in kg/s; for "hertz" (default) in kg s^-2 m^-1/2 and kg s^-1 m^-1/2 (docs/REFERENCE.md §4).
struct SpeciesSettings {
  std::string name = "glass";
  double diameter_m = 3.0e-3;
  double number_fraction = 1.0;
  double density_kg_m3 = 2470.0;
  double k = 2.0e6;
  double g_n = 15.0;
  double mu = 0.10;
  template <class V>
  void visit(V& v) {
    v("name", name, "species name");
    v("diameter_m", diameter_m, "diameter (m)");
    v("number_fraction", number_fraction, "share of the grains by number");
    v("density_kg_m3", density_kg_m3, "density (kg/m^3)");
    v("k", k, "normal stiffness");
    v("g_n", g_n, "normal damping");
    v("mu", mu, "grain-grain Coulomb coefficient");
  }
};

// [contact]: the contact model. The kernel variant is chosen once, at set-up.
struct ContactSettings {
  NormalModel normal = NormalModel::hertz;
  TangentialModel tangential = TangentialModel::coulomb;
  bool rotation = true;
  // Cundall spring stiffness as a fraction of the contact's current normal stiffness dF_n/dδ
  // (Mindlin's ratio 2(1-ν)/(2-ν) ≈ 0.82 for ν = 0.25 would be stiffer; 2/7 keeps the tangential
  // oscillation period above the normal one, so dt is set by the normal law).
  double tangential_stiffness_ratio = 2.0 / 7.0;
  double body_mu = 0.27;  // grain–intruder Coulomb coefficient (docs/REFERENCE.md §4)
  template <class V>
  void visit(V& v) {
    v("normal", normal, "hertz or linear");
    v("tangential", tangential, "none, coulomb or cundall");
    v("rotation", rotation, "integrate particle rotation");
    v("tangential_stiffness_ratio", tangential_stiffness_ratio, "k_t / (dF_n/d delta), cundall");
    v("body_mu", body_mu, "grain-intruder Coulomb coefficient");
  }
};

// [gravity]: declared or absent.
struct GravitySettings {
  std::vector<double> acceleration_m_s2{0.0, 0.0, -9.80665};
  template <class V>
  void visit(V& v) {
    v("acceleration_m_s2", acceleration_m_s2, "gravitational acceleration (m/s^2)");
  }
};

// [bed]: where the grains come from, and how `prepare` settles them.
struct BedSettings {
  BedSource source = BedSource::generate;
  std::string file;  // x,y,z,r: HDF5 bed file (dataset /bed/particles) or CSV
  int count = 500;
  int seed = 1;
  double fill_height_m = 0.0;             // insertion column height; 0: as needed for count
  double insert_packing_fraction = 0.30;  // loose random insertion
  double settle_ke_per_grain_j = 1e-9;    // settled when mean kinetic energy per grain is below
  double max_settle_s = 2.0;
  int taps = 0;                          // vertical taps after settling
  double tap_speed_m_s = 0.1;            // upward speed given to all grains per tap
  double target_packing_fraction = 0.0;  // stop tapping once reached (0: do all taps)
  template <class V>
  void visit(V& v) {
    v("source", source, "generate or file");
    v("file", file, "bed file (HDF5 /bed/particles or CSV x,y,z,r) when source = file");
    v("count", count, "number of grains to generate");
    v("seed", seed, "random seed of the insertion");
    v("fill_height_m", fill_height_m, "height of the insertion column (0: automatic)");
    v("insert_packing_fraction", insert_packing_fraction, "packing of the random insertion");
    v("settle_ke_per_grain_j", settle_ke_per_grain_j, "settling threshold (J per grain)");
    v("max_settle_s", max_settle_s, "settling time limit (s)");
    v("taps", taps, "number of taps after settling");
    v("tap_speed_m_s", tap_speed_m_s, "upward speed of one tap (m/s)");
    v("target_packing_fraction", target_packing_fraction, "stop tapping at this packing (0: off)");
  }
};

// [[intruder]]: a rigid rod (box primitive) dragged at constant velocity along +x, at depth
// depth_m (of its centre below the bed surface), its axis at psi_deg to the velocity in the
// horizontal plane.
struct IntruderSettings {
  std::string name = "rod";
  std::string kind = "rod";
  std::vector<double> size_m{0.040, 0.016, 0.016};  // length (axis), width, height
  double depth_m = 0.03;
  double psi_deg = 90.0;
  double speed_m_s = 0.1;
  double start_x_m = 0.0;  // x of the centre at t = 0; 0: a quarter of the box
  double y_m = 0.0;        // 0: the middle of the box
  template <class V>
  void visit(V& v) {
    v("name", name, "name in outputs");
    v("kind", kind, "rod");
    v("size_m", size_m, "length along the axis, width, height (m)");
    v("depth_m", depth_m, "depth of the centre below the bed surface (m)");
    v("psi_deg", psi_deg, "angle between axis and velocity (deg)");
    v("speed_m_s", speed_m_s, "drag speed along +x (m/s)");
    v("start_x_m", start_x_m, "x of the centre at t = 0 (0: a quarter of the box)");
    v("y_m", y_m, "y of the centre (0: middle of the box)");
  }
};

// [swimmer]: a chain of box segments in the horizontal plane whose joint angles follow the wave;
// its position and heading are free (Newton–Euler from the grain forces), its depth fixed or free.
struct SwimmerSettings {
  std::string name = "swimmer";
  int segments = 10;
  double length_m = 0.12;
  double width_m = 0.016;  // at the head
  double height_m = 0.016;
  double tail_width_ratio = 1.0;  // < 1: tapered linearly to this fraction at the tail
  double mass_kg = 0.014;
  WaveForm wave = WaveForm::sandfish;
  double a_over_lambda = 0.2;
  double xi = 1.0;
  double f_hz = 2.0;
  double beta0_rad = 0.0;  // robot form amplitude; 0: from the lab A/λ (dem/robot_wave.hpp)
  double depth_m = 0.03;
  bool free_depth = false;   // true: vertical motion from the grain forces and gravity
  double start_x_m = 0.0;    // 0: middle of the box
  double ramp_cycles = 0.5;  // the wave amplitude ramps up over this many cycles
  template <class V>
  void visit(V& v) {
    v("name", name, "name in outputs");
    v("segments", segments, "number of box segments");
    v("length_m", length_m, "body length (m)");
    v("width_m", width_m, "segment width at the head (m)");
    v("height_m", height_m, "segment height (m)");
    v("tail_width_ratio", tail_width_ratio, "tail width / head width (1: uniform)");
    v("mass_kg", mass_kg, "body mass (kg)");
    v("wave", wave, "sandfish or robot joint-angle formula (REFERENCE.md §4)");
    v("a_over_lambda", a_over_lambda, "wave amplitude over wavelength");
    v("xi", xi, "number of waves on the body");
    v("f_hz", f_hz, "undulation frequency (Hz)");
    v("beta0_rad", beta0_rad, "robot joint amplitude (0: from a_over_lambda)");
    v("depth_m", depth_m, "depth of the body axis below the bed surface (m; at t = 0 if free)");
    v("free_depth", free_depth, "depth free (vertical Newton from grain forces and gravity)");
    v("start_x_m", start_x_m, "x of the centre of mass at t = 0 (0: middle of the box)");
    v("ramp_cycles", ramp_cycles, "cycles over which the wave amplitude ramps up");
  }
};

// [recorders]: what is written; each is an effect with its own cost.
struct RecorderSettings {
  double interval_s = 1e-3;  // sampling of intruder forces and joint torques
  bool intruder_forces = true;
  bool joint_torques = true;
  bool granular_temperature_grid = false;
  std::vector<double> grid_cells{8, 4, 4};
  template <class V>
  void visit(V& v) {
    v("interval_s", interval_s, "sampling interval of forces and torques (s)");
    v("intruder_forces", intruder_forces, "record intruder forces");
    v("joint_torques", joint_torques, "record swimmer joint torques");
    v("granular_temperature_grid", granular_temperature_grid, "mean flow and temperature grid");
    v("grid_cells", grid_cells, "cells of the flow grid along x, y, z");
  }
};

// [run]
struct RunSettings {
  double duration_s = 0.1;
  double dt_fraction = 0.05;        // of the Hertz collision time (1/20, docs/REFERENCE.md §4)
  bool force_dt = false;            // allow dt_fraction > 0.2
  double expected_speed_m_s = 1.0;  // largest impact speed expected (sets the collision time)
  double skin_over_diameter = 0.2;  // Verlet skin in units of the largest diameter
  double ke_blowup_factor = 100.0;  // stop when KE exceeds this × (start KE + KE of all grains
                                    // at the expected speed)
  int threads = 0;                  // 0: OpenMP default
  // The overlap gate (dem/overlap.hpp): the 99th percentile of contact δ/r at rest and during a
  // run must not exceed overlap_p99_limit (docs/REFERENCE.md §4's 1 % for typical contacts; a run
  // above it is flagged, a loaded bed refused); a loaded bed whose largest δ/r exceeds
  // max_initial_overlap is refused too.
  double overlap_p99_limit = 0.01;
  double max_initial_overlap = 0.05;
  template <class V>
  void visit(V& v) {
    v("duration_s", duration_s, "simulated time (s)");
    v("dt_fraction", dt_fraction, "time step over the Hertz collision time");
    v("force_dt", force_dt, "accept dt_fraction above 0.2");
    v("expected_speed_m_s", expected_speed_m_s, "largest expected impact speed (m/s)");
    v("skin_over_diameter", skin_over_diameter, "Verlet skin over the largest diameter");
    v("ke_blowup_factor", ke_blowup_factor, "kinetic-energy blow-up factor that stops a run");
    v("threads", threads, "OpenMP threads (0: default)");
    v("overlap_p99_limit", overlap_p99_limit, "99th percentile of overlap / radius accepted");
    v("max_initial_overlap", max_initial_overlap, "largest overlap / radius of a loaded bed");
  }
};

struct Scene {
  std::filesystem::path file;  // where it was loaded from (for messages)
  ContainerSettings container;
  std::vector<SpeciesSettings> species;
  ContactSettings contact;
  std::optional<GravitySettings> gravity;
  BedSettings bed;
  std::vector<IntruderSettings> intruders;
  std::optional<SwimmerSettings> swimmer;
  RecorderSettings recorders;
  RunSettings run;
};

// Loads and validates a scene; InputError naming the file, the key (with its line) and the value.
Scene load_scene(const std::filesystem::path& path);
Scene parse_scene(const std::string& text, const std::string& source_name);
// Validation shared by both (also after a caller edits a scene in code).
void validate_scene(const Scene& scene);

}  // namespace scincus::dem
