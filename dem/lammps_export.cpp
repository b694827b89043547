// The LAMMPS deck generator. Every number that enters the deck is written with 17 significant
// digits, so the exported scene is the scene, not a rounded copy of it.
#include "dem/lammps_export.hpp"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/atomic_directory.hpp"
#include "core/atomic_output.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/bed.hpp"
#include "dem/intruders.hpp"
#include "dem/simulation.hpp"

namespace scincus::dem {
namespace {

std::string num(double v) {
  return fmt::format("{:.17g}", v);
}

// LAMMPS IDs (groups, fixes, computes, variables, regions) allow letters, digits and '_' only:
// other characters become '_', and species IDs carry their type number so they stay distinct.
std::string lammps_id(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  }
  return out;
}
std::string species_id(const Scene& scene, std::size_t a) {
  // Appended piecewise: GCC 12 gives a false -Wrestrict on "literal" + std::string.
  std::string id = fmt::format("t{}_", a + 1);
  id += lammps_id(scene.species[a].name);
  return id;
}

double sphere_mass(double r, double density) {
  return density * 4.0 / 3.0 * core::kPi * r * r * r;
}

// The engine's mixing rule for unlike species (dem/engine.cpp): arithmetic means of k, G_n, μ.
PairCoefficients pair_coefficients(const SpeciesSettings& a, const SpeciesSettings& b) {
  return {0.5 * (a.k + b.k), 0.5 * (a.g_n + b.g_n), 0.5 * (a.mu + b.mu)};
}

// "hertz k_n eta damping viscoelastic tangential ... limit_damping" (or hooke/velocity).
std::string model_args(const Scene& scene, const LammpsContact& c, bool body_contact) {
  std::string s;
  if (scene.contact.normal == NormalModel::hertz) {
    s = "hertz " + num(c.k_n) + " " + num(c.eta_n0) + " damping viscoelastic";
  } else {
    s = "hooke " + num(c.k_n) + " " + num(c.eta_n0) + " damping velocity";
  }
  // Grain–body and grain–wall contacts are Coulomb in scincus even for a Cundall scene
  // (dem/intruders.hpp); walls keep a history there, so only the rod drops it.
  const TangentialModel t = (body_contact && scene.contact.tangential == TangentialModel::cundall)
                                ? TangentialModel::coulomb
                                : scene.contact.tangential;
  switch (t) {
    case TangentialModel::none:
      s += " tangential linear_nohistory 0 0";
      break;
    case TangentialModel::coulomb:
      s += " tangential linear_nohistory " + num(c.x_gamma_t) + " " + num(c.mu);
      break;
    case TangentialModel::cundall:
      s += " tangential mindlin " + num(c.k_t) + " 0 " + num(c.mu);
      break;
  }
  return s + " limit_damping";
}

LammpsContact contact_for(const Scene& scene, const PairCoefficients& c, double r_eff, double m_eff,
                          double inv_mass_sum, double dt, double ref, bool body_contact) {
  Scene s = scene;
  if (body_contact && s.contact.tangential == TangentialModel::cundall) {
    s.contact.tangential = TangentialModel::coulomb;
  }
  return lammps_contact(c, r_eff, m_eff, inv_mass_sum, s, dt, ref);
}

}  // namespace

LammpsContact lammps_contact(const PairCoefficients& c, double r_eff, double m_eff,
                             double inv_mass_sum, const Scene& scene, double dt_s,
                             double reference_overlap_over_radius) {
  LammpsContact out;
  out.mu = scene.contact.tangential == TangentialModel::none ? 0.0 : c.mu;
  const bool hertz = scene.contact.normal == NormalModel::hertz;
  const double sqrt_r = std::sqrt(r_eff);
  // hertz: F = k_n a δ, a = √(R δ); viscoelastic: η_n0 a m_eff. hooke: F = k_n δ; velocity: η_n0.
  out.k_n = hertz ? c.k / sqrt_r : c.k;
  out.eta_n0 = hertz ? c.g_n / (m_eff * sqrt_r) : c.g_n;
  if (scene.contact.tangential == TangentialModel::coulomb) {
    const double inv_m_t = inv_mass_sum * (scene.contact.rotation ? 3.5 : 1.0);
    const double stop_gain = 0.5 / (inv_m_t * dt_s);
    const double a_ref = hertz ? r_eff * std::sqrt(reference_overlap_over_radius) : 1.0;
    const double damp_normal = hertz ? out.eta_n0 * a_ref * m_eff : out.eta_n0;
    out.x_gamma_t = damp_normal > 0.0 ? stop_gain / damp_normal : 0.0;
  } else if (scene.contact.tangential == TangentialModel::cundall) {
    // scincus: k_t,contact = ratio · dF_n/dδ = ratio · 3/2 k √δ (hertz) or ratio · k (linear).
    // LAMMPS mindlin: k_t a = k_t √R √δ; linear_history: k_t.
    out.k_t = hertz ? scene.contact.tangential_stiffness_ratio * 1.5 * c.k / sqrt_r
                    : scene.contact.tangential_stiffness_ratio * c.k;
  }
  return out;
}

namespace {

// Scenes whose physics LAMMPS would not reproduce: InputError.
void require_exportable(const Scene& scene) {
  const std::string file = scene.file.string();
  if (scene.swimmer) {
    throw core::InputError(file, "swimmer", scene.swimmer->name,
                           "a scene without [swimmer] (export-lammps writes rods, walls and "
                           "gravity; the swimmer's free-body dynamics are scincus-only)");
  }
  if (scene.contact.normal == NormalModel::linear &&
      scene.contact.tangential == TangentialModel::cundall) {
    throw core::InputError(file, "contact.tangential", "cundall",
                           "coulomb or none with normal = \"linear\" (LAMMPS linear_history "
                           "is not exported)");
  }
}

// The deck's time step, collision time, step count and steps between force samples.
void set_schedule(LammpsDeck& deck, const Scene& scene, const LammpsExportOptions& options) {
  const double dt = scene_time_step(scene);
  deck.dt_s = dt;
  deck.collision_time_s = scene_collision_time(scene);
  deck.steps =
      options.steps ? *options.steps : std::int64_t(std::llround(scene.run.duration_s / dt));
  deck.record_every = std::max<std::int64_t>(1, std::llround(scene.recorders.interval_s / dt));
}

// Grains: species radii must be the nominal ones (the per-type damping uses them).
void require_nominal_radii(const Scene& scene, const Particles& grains) {
  const std::string file = scene.file.string();
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const int s = grains.species[i];
    const double nominal = 0.5 * scene.species[std::size_t(s)].diameter_m;
    if (std::abs(grains.radius[i] - nominal) > 0.02 * nominal) {
      throw core::InputError(
          file, "bed",
          "grain " + std::to_string(i) + " radius " + core::format_value(grains.radius[i]),
          "a radius within 2 % of its species' diameter / 2");
    }
  }
}

// The bed at t = 0: its surface, the rods' boxes there, and the grains the deck starts from
// (those inside a rod dropped when options.remove_overlapping). Returns the boxes.
std::vector<BodyBox> place_grains(LammpsDeck& deck, const Scene& scene, Particles& grains,
                                  const LammpsExportOptions& options) {
  deck.surface_z_m = bed_surface_z(grains);
  auto boxes = initial_intruder_boxes(scene, deck.surface_z_m);
  if (options.remove_overlapping) deck.removed_for_intruders = remove_overlapping(grains, boxes);
  deck.grains = int(grains.size());
  return boxes;
}

// The simulation box of data.bed (the container, grown to hold every grain), and whether any
// grain has a velocity or angular velocity to write.
struct BedExtent {
  double lo[3], hi[3];
  bool moving;
};

// The extent of the grains in the scene's container.
BedExtent bed_extent(const Scene& scene, const Particles& grains) {
  const auto& box = scene.container.size_m;
  BedExtent e{{0.0, 0.0, 0.0}, {box[0], box[1], box[2]}, false};
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const double r = grains.radius[i];
    const double c[3] = {grains.x[i], grains.y[i], grains.z[i]};
    for (int d = 0; d < 3; ++d) {
      e.lo[d] = std::min(e.lo[d], c[d] - r);
      e.hi[d] = std::max(e.hi[d], c[d] + r);
    }
    if (grains.vx[i] != 0.0 || grains.vy[i] != 0.0 || grains.vz[i] != 0.0 || grains.wx[i] != 0.0 ||
        grains.wy[i] != 0.0 || grains.wz[i] != 0.0) {
      e.moving = true;
    }
  }
  return e;
}

// data.bed: the box, one atom per grain, and the velocities when any grain moves.
std::string data_file(const Scene& scene, const Particles& grains) {
  const std::size_t ns = scene.species.size();
  const BedExtent e = bed_extent(scene, grains);
  std::ostringstream d;
  d << "LAMMPS data file written by scincus dem export-lammps (atom_style sphere, SI)\n\n";
  d << grains.size() << " atoms\n" << ns << " atom types\n\n";
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    d << num(e.lo[k]) << " " << num(e.hi[k]) << " " << axis[k] << "lo " << axis[k] << "hi\n";
  }
  d << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < grains.size(); ++i) {
    const auto& sp = scene.species[std::size_t(grains.species[i])];
    d << (i + 1) << " " << (grains.species[i] + 1) << " " << num(2.0 * grains.radius[i]) << " "
      << num(sp.density_kg_m3) << " " << num(grains.x[i]) << " " << num(grains.y[i]) << " "
      << num(grains.z[i]) << "\n";
  }
  if (e.moving) {
    d << "\nVelocities\n\n";
    for (std::size_t i = 0; i < grains.size(); ++i) {
      d << (i + 1) << " " << num(grains.vx[i]) << " " << num(grains.vy[i]) << " "
        << num(grains.vz[i]) << " " << num(grains.wx[i]) << " " << num(grains.wy[i]) << " "
        << num(grains.wz[i]) << "\n";
    }
  }
  return d.str();
}

// The notes: what differs from scincus's engine, and by how much (ref: the reference overlap).
std::vector<std::string> deck_notes(const Scene& scene, double ref) {
  std::vector<std::string> notes;
  notes.push_back(
      "normal: exact. LAMMPS hertz F = k_n a delta, a = sqrt(R_eff delta), with k_n = "
      "k/sqrt(R_eff);"
      " viscoelastic damping eta_n0 a m_eff v_n with eta_n0 = G_n/(m_eff sqrt(R_eff)): F = k "
      "delta^3/2 - G_n v_n delta^1/2; limit_damping keeps it non-attractive as in scincus.");
  notes.push_back(
      "per-type damping uses the species' nominal radius and mass; a grain whose radius differs by "
      "e from its species' has G_n off by about 3.5 e (beds written by scincus use nominal "
      "radii).");
  if (scene.contact.tangential == TangentialModel::coulomb) {
    notes.push_back(fmt::format(
        "tangential: Coulomb without history maps to linear_nohistory, F_t = min(mu F_n, gamma_t "
        "|v_t|). scincus caps gamma at the one-step stop gain m_t/(2 dt); LAMMPS's gamma_t = x_gt "
        "eta_n0 a m_eff grows as sqrt(delta): x_gt makes them equal at delta = {} R_eff, and below "
        "that LAMMPS's cap is lower (half at delta/4). Both are exactly Coulomb for slip faster "
        "than "
        "mu F_n / gamma (about 1e-4 m/s for 3 mm glass under its own weight).",
        ref));
  } else if (scene.contact.tangential == TangentialModel::cundall) {
    notes.push_back(
        "tangential: Cundall spring maps to mindlin with k_t = ratio 3/2 k_n (so k_t a = ratio "
        "dF_n/d delta, scincus's stiffness) and no tangential damping. LAMMPS projects the history "
        "onto the tangent plane only when its normal part exceeds 1e-16 mu F_n and then rescales "
        "it "
        "to keep its length; scincus projects every step without rescaling (a difference of order "
        "(rotation of the normal per step)^2). Rod contacts stay Coulomb (linear_nohistory), as in "
        "scincus.");
  }
  notes.push_back(
      "rod: a moving block region (smooth flat faces, edges and corners from the nearest surface "
      "point, as scincus's sphere-box contact), its force summed from fix wall/gran/region "
      "contacts; walls: fix wall/gran per species (scincus walls are planes of infinite mass).");
  notes.push_back(
      "integration: velocity Verlet with nve/sphere (scincus: kick-drift-kick velocity Verlet, "
      "same "
      "order); the neighbour skin is the scene's; LAMMPS sums forces in a rank-dependent order, so "
      "runs on different rank counts agree only statistically after contacts chaos sets in.");
  return notes;
}

// Nominal radius and mass per species: the per-type coefficients use them.
struct SpeciesScales {
  std::vector<double> r, m;
};

// The scene's species' nominal radii and masses.
SpeciesScales species_scales(const Scene& scene) {
  const std::size_t ns = scene.species.size();
  SpeciesScales scales{std::vector<double>(ns), std::vector<double>(ns)};
  std::vector<double>& r = scales.r;
  std::vector<double>& m = scales.m;
  for (std::size_t a = 0; a < ns; ++a) {
    r[a] = 0.5 * scene.species[a].diameter_m;
    m[a] = sphere_mass(r[a], scene.species[a].density_kg_m3);
  }
  return scales;
}

// in.scincus's header (the notes as comments), units, boundary, processors, the data file, one
// group per species and the neighbour settings.
void write_preamble(std::ostringstream& in, const Scene& scene, const LammpsDeck& deck,
                    const std::string& label) {
  const std::size_t ns = scene.species.size();
  const double dt = deck.dt_s;
  in << "# LAMMPS input written by scincus dem export-lammps from " << label << "\n";
  in << "# Needs LAMMPS with the GRANULAR package (tested with Debian's lammps 20220106, 29 Sep "
        "2021 update 2).\n";
  in << "# Run: lmp -in in.scincus    or    mpirun -np N lmp -in in.scincus\n";
  in << "# " << deck.grains << " grains, dt = " << num(dt) << " s (" << scene.run.dt_fraction
     << " of the Hertz collision time " << num(deck.collision_time_s) << " s), " << deck.steps
     << " steps.\n#\n# How this deck maps scincus's contact law (docs/REFERENCE.md §4-5):\n";
  for (const auto& n : deck.notes) in << "#  - " << n << "\n";
  in << "\nunits si\natom_style sphere\ndimension 3\n";
  in << "boundary fm fm fm\n";
  in << "newton off\ncomm_modify vel yes\n";
  in << "# A bed is shallow and wide: split it in x and y only (docs/SCALING.md).\n";
  in << "processors * * 1\n";
  in << "read_data data.bed\n\n";
  for (std::size_t a = 0; a < ns; ++a) {
    in << "group " << species_id(scene, a) << " type " << (a + 1) << "  # " << scene.species[a].name
       << "\n";
  }
  in << "neighbor " << num(scene_skin(scene)) << " bin\nneigh_modify delay 0 every 1 check yes\n\n";
}

// Pair coefficients per type pair.
void write_pair_coefficients(std::ostringstream& in, const Scene& scene,
                             const SpeciesScales& scales, double dt, double ref) {
  const std::size_t ns = scene.species.size();
  const std::vector<double>& r = scales.r;
  const std::vector<double>& m = scales.m;
  in << "pair_style granular\n";
  for (std::size_t a = 0; a < ns; ++a) {
    for (std::size_t b = a; b < ns; ++b) {
      const PairCoefficients pc = pair_coefficients(scene.species[a], scene.species[b]);
      const double r_eff = r[a] * r[b] / (r[a] + r[b]);
      const double m_eff = m[a] * m[b] / (m[a] + m[b]);
      const auto c = contact_for(scene, pc, r_eff, m_eff, 1.0 / m[a] + 1.0 / m[b], dt, ref, false);
      in << "# " << scene.species[a].name << "-" << scene.species[b].name << ": k = " << num(pc.k)
         << ", G_n = " << num(pc.g_n) << ", R_eff = " << num(r_eff) << " m, m_eff = " << num(m_eff)
         << " kg\n";
      in << "pair_coeff " << (a + 1) << " " << (b + 1) << " " << model_args(scene, c, false)
         << "\n";
    }
  }
  in << "\n";
}

// Walls: one fix per species and axis (wall coefficients depend on the grain's R and m).
void write_walls(std::ostringstream& in, const Scene& scene, const SpeciesScales& scales, double dt,
                 double ref) {
  const std::size_t ns = scene.species.size();
  const std::vector<double>& r = scales.r;
  const std::vector<double>& m = scales.m;
  const auto& box = scene.container.size_m;
  const auto& ct = scene.container;
  for (std::size_t a = 0; a < ns; ++a) {
    const auto& sp = scene.species[a];
    const PairCoefficients wc{sp.k, sp.g_n, ct.wall_mu};
    const std::string g = species_id(scene, a);
    const auto c = contact_for(scene, wc, r[a], m[a], 1.0 / m[a], dt, ref, false);
    const std::string args = model_args(scene, c, false);
    if (ct.walls_x) {
      in << "fix wall_x_" << g << " " << g << " wall/gran granular " << args << " xplane 0 "
         << num(box[0]) << "\n";
    }
    if (ct.walls_y) {
      in << "fix wall_y_" << g << " " << g << " wall/gran granular " << args << " yplane 0 "
         << num(box[1]) << "\n";
    }
    if (ct.floor || ct.ceiling) {
      in << "fix wall_z_" << g << " " << g << " wall/gran granular " << args << " zplane "
         << (ct.floor ? "0" : "NULL") << " " << (ct.ceiling ? num(box[2]) : "NULL") << "\n";
    }
  }
}

// Gravity.
void write_gravity(std::ostringstream& in, const Scene& scene) {
  if (scene.gravity) {
    const auto& g = scene.gravity->acceleration_m_s2;
    const double gm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (gm > 0.0) {
      in << "fix gravity all gravity " << num(gm) << " vector " << num(g[0] / gm) << " "
         << num(g[1] / gm) << " " << num(g[2] / gm) << "\n";
    }
  }
}

// One rod's comment line, position variables and block region n: rotated by psi about z, then
// moved along +x at the drag speed.
void write_rod_region(std::ostringstream& in, const Scene& scene, const IntruderSettings& rod,
                      const BodyBox& b, const std::string& n) {
  in << "\n# intruder '" << rod.name << "': " << num(rod.size_m[0]) << " x " << num(rod.size_m[1])
     << " x " << num(rod.size_m[2]) << " m, psi = " << num(rod.psi_deg) << " deg, centre ("
     << num(b.centre.x) << ", " << num(b.centre.y) << ", " << num(b.centre.z) << ") m at t = 0, "
     << num(rod.speed_m_s) << " m/s along +x; grain-rod mu = " << num(scene.contact.body_mu)
     << "\n";
  in << "variable " << n << "_x equal " << num(b.centre.x) << "+" << num(rod.speed_m_s)
     << "*step*dt\n";
  in << "variable " << n << "_y equal " << num(b.centre.y) << "\n";
  in << "variable " << n << "_z equal " << num(b.centre.z) << "\n";
  in << "variable " << n << "_psi equal " << num(core::deg_to_rad(rod.psi_deg)) << "\n";
  in << "region " << n << " block " << num(-b.half.x) << " " << num(b.half.x) << " "
     << num(-b.half.y) << " " << num(b.half.y) << " " << num(-b.half.z) << " " << num(b.half.z)
     << " side out units box move v_" << n << "_x v_" << n << "_y v_" << n << "_z rotate v_" << n
     << "_psi 0 0 0 0 0 1\n";
}

// The force on rod n: a wall/gran/region fix per species, their sum with the sign turned, and
// its output every record_every steps. Returns the output file's name.
std::string write_rod_force(std::ostringstream& in, const Scene& scene, const SpeciesScales& scales,
                            double dt, double ref, const std::string& n,
                            std::int64_t record_every) {
  const std::size_t ns = scene.species.size();
  const std::vector<double>& r = scales.r;
  const std::vector<double>& m = scales.m;
  std::string sum_x, sum_y, sum_z;
  for (std::size_t a = 0; a < ns; ++a) {
    const auto& sp = scene.species[a];
    const PairCoefficients bc{sp.k, sp.g_n, scene.contact.body_mu};
    const auto c = contact_for(scene, bc, r[a], m[a], 1.0 / m[a], dt, ref, true);
    const std::string g = species_id(scene, a);
    const std::string f = n + "_" + g;
    in << "fix " << f << " " << g << " wall/gran/region granular " << model_args(scene, c, true)
       << " region " << n << " contacts\n";
    in << "compute " << f << "_f " << g << " reduce sum f_" << f << "[2] f_" << f << "[3] f_" << f
       << "[4]\n";
    sum_x += "-c_" + f + "_f[1]";
    sum_y += "-c_" + f + "_f[2]";
    sum_z += "-c_" + f + "_f[3]";
  }
  in << "# force of the grains on the rod = minus the rod's force on the grains\n";
  in << "variable " << n << "_fx equal " << sum_x << "\n";
  in << "variable " << n << "_fy equal " << sum_y << "\n";
  in << "variable " << n << "_fz equal " << sum_z << "\n";
  const std::string out_file = n + "_force.txt";
  in << "fix " << n << "_out all ave/time " << record_every << " 1 " << record_every << " v_" << n
     << "_fx v_" << n << "_fy v_" << n << "_fz file " << out_file << " format \" %.17g\"\n";
  return out_file;
}

// What the import needs of one rod, its forces in out_file.
LammpsRod rod_record(const IntruderSettings& rod, const BodyBox& b, const std::string& out_file) {
  LammpsRod lr;
  lr.name = rod.name;
  lr.file = out_file;
  lr.psi_deg = rod.psi_deg;
  lr.depth_m = rod.depth_m;
  lr.area_m2 = rod.size_m[0] * rod.size_m[2];
  lr.axis = b.axis[0];
  return lr;
}

// Rods: a block region rotated by psi about z, then moved along +x at the drag speed. Each rod's
// record goes to deck.rods; returns the thermo columns (each rod's drag force).
std::vector<std::string> write_rods(std::ostringstream& in, LammpsDeck& deck, const Scene& scene,
                                    const std::vector<BodyBox>& boxes, const SpeciesScales& scales,
                                    double ref) {
  std::vector<std::string> thermo_extra;
  for (std::size_t k = 0; k < scene.intruders.size(); ++k) {
    const auto& rod = scene.intruders[k];
    const BodyBox& b = boxes[k];
    const std::string n = "rod_" + lammps_id(rod.name);
    write_rod_region(in, scene, rod, b, n);
    const std::string out_file =
        write_rod_force(in, scene, scales, deck.dt_s, ref, n, deck.record_every);
    thermo_extra.push_back("v_" + n + "_fx");
    deck.rods.push_back(rod_record(rod, b, out_file));
  }
  return thermo_extra;
}

// The integrator, time step, thermo output (thermo_outputs lines over the run) and the run.
void write_run(std::ostringstream& in, const Scene& scene, const LammpsDeck& deck,
               const std::vector<std::string>& thermo_extra, int thermo_outputs) {
  in << "\n"
     << (scene.contact.rotation ? "fix integrate all nve/sphere\n" : "fix integrate all nve\n");
  in << "timestep " << num(deck.dt_s) << "\n";
  const std::int64_t every = std::max<std::int64_t>(1, deck.steps / std::max(1, thermo_outputs));
  in << "thermo_style custom step time atoms ke cpu";
  for (const auto& t : thermo_extra) in << " " << t;
  in << "\nthermo_modify norm no flush yes\nthermo " << every << "\n";
  in << "run " << deck.steps << "\n";
  in << "print \"scincus: run done: " << deck.steps << " steps\"\n";
}

// in.scincus, section by section; the rods' records go to deck.rods.
std::string input_file(LammpsDeck& deck, const Scene& scene, const std::vector<BodyBox>& boxes,
                       const LammpsExportOptions& options) {
  const double dt = deck.dt_s;
  const double ref = options.reference_overlap_over_radius;
  const SpeciesScales scales = species_scales(scene);
  std::ostringstream in;
  const std::string label = options.scene_label.empty() ? scene.file.string() : options.scene_label;
  write_preamble(in, scene, deck, label);
  write_pair_coefficients(in, scene, scales, dt, ref);
  write_walls(in, scene, scales, dt, ref);
  write_gravity(in, scene);
  const std::vector<std::string> thermo_extra = write_rods(in, deck, scene, boxes, scales, ref);
  write_run(in, scene, deck, thermo_extra, options.thermo_outputs);
  return in.str();
}

// scincus_lammps.toml: what import-lammps reads back.
std::string manifest_file(const LammpsDeck& deck) {
  std::ostringstream mf;
  mf << "# What scincus dem import-lammps reads back; written by export-lammps.\n";
  mf << "scene = \"scene.toml\"\n";
  mf << "dt_s = " << num(deck.dt_s) << "\n";
  mf << "collision_time_s = " << num(deck.collision_time_s) << "\n";
  mf << "steps = " << deck.steps << "\n";
  mf << "record_every = " << deck.record_every << "\n";
  mf << "grains = " << deck.grains << "\n";
  mf << "removed_for_intruders = " << deck.removed_for_intruders << "\n";
  mf << "surface_z_m = " << num(deck.surface_z_m) << "\n";
  for (const auto& lr : deck.rods) {
    mf << "\n[[rod]]\nname = \"" << lr.name << "\"\nfile = \"" << lr.file << "\"\n";
    mf << "psi_deg = " << num(lr.psi_deg) << "\ndepth_m = " << num(lr.depth_m) << "\n";
    mf << "area_m2 = " << num(lr.area_m2) << "\n";
    mf << "axis = [" << num(lr.axis.x) << ", " << num(lr.axis.y) << ", " << num(lr.axis.z) << "]\n";
  }
  return mf.str();
}

}  // namespace

LammpsDeck make_lammps_deck(const Scene& scene, Particles grains,
                            const LammpsExportOptions& options) {
  require_exportable(scene);
  LammpsDeck deck;
  set_schedule(deck, scene, options);
  require_nominal_radii(scene, grains);
  const std::vector<BodyBox> boxes = place_grains(deck, scene, grains, options);
  deck.data = data_file(scene, grains);
  deck.notes = deck_notes(scene, options.reference_overlap_over_radius);
  deck.input = input_file(deck, scene, boxes, options);
  deck.manifest = manifest_file(deck);
  return deck;
}

namespace {

// The deck's four files, written into a folder as it is (a staging folder).
void write_deck_files(const std::filesystem::path& dir, const LammpsDeck& deck,
                      const std::string& scene_text) {
  core::write_text_file(dir / "data.bed", deck.data);
  core::write_text_file(dir / "scene.toml", scene_text);
  core::write_text_file(dir / "scincus_lammps.toml", deck.manifest);
  core::write_text_file(dir / "in.scincus", deck.input);
}

}  // namespace

void write_lammps_deck(const std::filesystem::path& dir, const LammpsDeck& deck,
                       const std::string& scene_text,
                       const std::vector<std::filesystem::path>& inputs) {
  core::AtomicDirectory folder(dir, inputs);
  write_deck_files(folder.staging(), deck, scene_text);
  folder.commit();
}

LammpsDeck export_lammps_deck(const std::filesystem::path& scene_file,
                              const std::filesystem::path& bed_file,
                              const std::filesystem::path& dir, LammpsExportOptions options,
                              int threads) {
  const Scene scene = load_scene(scene_file);
  // The folder is checked before the (possibly long) bed preparation: it may not be a folder of
  // the user's, nor hold the scene or a bed file.
  std::vector<std::filesystem::path> inputs = {scene_file};
  if (!bed_file.empty()) inputs.push_back(bed_file);
  if (!scene.bed.file.empty()) {
    const std::filesystem::path named = scene.bed.file;
    inputs.push_back(named);
    if (named.is_relative()) inputs.push_back(scene_file.parent_path() / named);
  }
  core::AtomicDirectory folder(dir, inputs);
  if (options.scene_label.empty()) options.scene_label = scene_file.filename().string();
  const LammpsDeck deck =
      make_lammps_deck(scene, load_grains(scene, bed_file, threads), std::move(options));
  write_deck_files(folder.staging(), deck, core::read_text_file(scene_file));
  folder.commit();
  return deck;
}

}  // namespace scincus::dem
