#pragma once
// Exporting a scene to LAMMPS (pair_style granular, MPI): an input deck in.scincus and a data file
// data.bed that run unchanged with `lmp -in in.scincus` and `mpirun -np N lmp -in in.scincus`, so a
// lab that outgrows one machine runs the same scene on a cluster. `scincus dem import-lammps` reads
// the deck's outputs back (dem/lammps_import.hpp).
//
// The contact law maps exactly (docs/REFERENCE.md §5, checked against LAMMPS's pair_granular.cpp):
// LAMMPS `hertz` is F = k_n a δ with the contact radius a = √(R_eff δ), and `damping viscoelastic`
// is F = −η_n0 a m_eff v_n, so k_n = k / √R_eff and η_n0 = G_n / (m_eff √R_eff) give F = k δ^{3/2}
// − G_n v_n δ^{1/2}; `limit_damping` keeps it from turning attractive, as scincus does. What does
// not map exactly is said in the deck's header (LammpsDeck::notes).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dem/contact.hpp"
#include "dem/engine.hpp"
#include "dem/scene.hpp"

namespace scincus::dem {

// One contact's coefficients in LAMMPS's granular terms (SI).
struct LammpsContact {
  double k_n = 0.0;     // hertz: k / √R_eff (Pa)
  double eta_n0 = 0.0;  // viscoelastic: G_n / (m_eff √R_eff) (1/(s·m))
  double mu = 0.0;      // Coulomb coefficient
  double x_gamma_t =
      0.0;           // tangential damping over normal damping (linear_nohistory cap, mindlin 0)
  double k_t = 0.0;  // mindlin tangential stiffness (Pa; cundall only): F_t = k_t a ξ
};

// Coefficients for a contact of effective radius r_eff and mass m_eff (a wall or rod: the grain's
// own r and m). For Coulomb friction LAMMPS's linear_nohistory force is min(μ F_n, γ_t |v_t|) with
// γ_t = x_γt η_n0 a m_eff growing as √δ, while scincus caps it at a fixed stop gain
// γ_s = 1/2 · m_t / dt (1/m_t = 7/2 Σ 1/m with rotation); x_γt is chosen so that γ_t = γ_s at
// δ = reference_overlap_over_radius · R_eff (below it LAMMPS's cap is lower, as √δ).
// For Cundall, LAMMPS `mindlin` with k_t = ratio · 3/2 · k_n gives k_t a = ratio · dF_n/dδ, the
// stiffness scincus uses, and x_γt = 0 (no tangential damping in either engine).
LammpsContact lammps_contact(const PairCoefficients& c, double r_eff, double m_eff,
                             double inv_mass_sum, const Scene& scene, double dt_s,
                             double reference_overlap_over_radius);

struct LammpsExportOptions {
  // Overlap (over R_eff) at which LAMMPS's viscous tangential cap equals scincus's (Coulomb only).
  double reference_overlap_over_radius = 0.01;
  std::optional<std::int64_t> steps;  // overrides run.duration_s / dt
  int thermo_outputs = 20;            // thermo lines over the run
  bool remove_overlapping = true;     // drop grains inside the intruders at t = 0 (as `dem run`)
  std::string scene_label;            // for the deck's header (default: the scene file)
};

// Per-rod information the import needs (also written to DIR/scincus_lammps.toml).
struct LammpsRod {
  std::string name;
  std::string file;  // force output, relative to the deck's folder
  double psi_deg = 0.0;
  double depth_m = 0.0;
  double area_m2 = 0.0;
  Vec3 axis;
};

struct LammpsDeck {
  std::string input;     // in.scincus
  std::string data;      // data.bed
  std::string manifest;  // scincus_lammps.toml: what import-lammps reads back
  int grains = 0;
  int removed_for_intruders = 0;
  double dt_s = 0.0;
  double collision_time_s = 0.0;
  std::int64_t steps = 0;
  std::int64_t record_every = 0;  // steps between force samples
  double surface_z_m = 0.0;
  std::vector<LammpsRod> rods;
  std::vector<std::string> notes;  // what differs from scincus's engine, and by how much
};

// Builds the deck for a scene and its grains (positions, radii, species; velocities and angular
// velocities are written when any is non-zero). InputError for what LAMMPS cannot express
// (a swimmer, the linear normal law, a grain radius that is not its species' within 2 %).
LammpsDeck make_lammps_deck(const Scene& scene, Particles grains,
                            const LammpsExportOptions& options = {});

// Writes in.scincus, data.bed, scincus_lammps.toml and scene.toml (the scene's text, so that the
// import can write a run file with the settings used) into dir. dir follows the output-folder rule
// (core::AtomicDirectory): new, empty or written by scincus (a .scincus-manifest lists its files;
// LAMMPS's own outputs there are left alone), never a folder of the user's or one holding an input.
void write_lammps_deck(const std::filesystem::path& dir, const LammpsDeck& deck,
                       const std::string& scene_text,
                       const std::vector<std::filesystem::path>& inputs = {});

// `scincus dem export-lammps`: loads the scene, checks dir (as above, the scene and bed files
// protected) before the grains are prepared, builds the deck and writes it. An empty
// options.scene_label becomes the scene file's name.
LammpsDeck export_lammps_deck(const std::filesystem::path& scene_file,
                              const std::filesystem::path& bed_file,
                              const std::filesystem::path& dir, LammpsExportOptions options = {},
                              int threads = 0);

}  // namespace scincus::dem
