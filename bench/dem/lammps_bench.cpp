// bench_dem_lammps: throughput of scincus's DEM engine against LAMMPS on the same dense bed
// (issue #8, docs/SCALING.md). One run measures everything: the bed is built once (an fcc stack of
// bidisperse 3.0/3.4 mm glass, 50:50 by number, settled under gravity in LAMMPS (one rank) and read
// back), then the same scene, contact law, dt and step count run in LAMMPS on 1 and 2 MPI ranks and
// in scincus on 1 and 2 threads. Particle-steps/s = grains × steps / wall time of the stepping loop
// (LAMMPS's "Loop time", scincus's run loop), and per CPU-second (LAMMPS: loop time × ranks × its
// "% CPU use"; scincus: process CPU time of the whole run, set-up included), which is what
// compares on a shared machine.
//
//   bench_dem_lammps [--grains 20000] [--steps 1000] [--settle-steps 3000] [--out DIR]
//   [--no-scincus]
#include <sys/wait.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/version.hpp"
#include "dem/bed.hpp"
#include "dem/intruders.hpp"
#include "dem/lammps_export.hpp"
#include "dem/simulation.hpp"

namespace dem = scincus::dem;

namespace {

const char* kScene = R"(
[container]
size_m = [0.20, 0.10, 0.10]
wall_mu = 0.1
[[species]]
name = "small"
diameter_m = 0.0030
number_fraction = 0.5
[[species]]
name = "large"
diameter_m = 0.0034
number_fraction = 0.5
[contact]
tangential = "coulomb"
rotation = true
[gravity]
[run]
duration_s = 0.01
)";

// fcc sites of the large diameter filling the footprint from the floor up; species drawn 50:50.
dem::Particles lattice(const dem::Scene& scene, int count, unsigned seed) {
  dem::Particles p;
  const double big = scene.species[1].diameter_m * 1.0001;
  const double a = big * std::sqrt(2.0);
  const auto& box = scene.container.size_m;
  const double offs[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::mt19937 rng(seed);
  const int nx = int((box[0] - big) / a) + 1, ny = int((box[1] - big) / a) + 1;
  for (int k = 0; int(p.size()) < count && k < 1000; ++k) {
    for (int j = 0; j < ny && int(p.size()) < count; ++j) {
      for (int i = 0; i < nx && int(p.size()) < count; ++i) {
        for (const auto& o : offs) {
          const double r_site = 0.5 * big;
          const double x = r_site + (i + o[0]) * a, y = r_site + (j + o[1]) * a,
                       z = r_site + (k + o[2]) * a;
          if (x > box[0] - r_site || y > box[1] - r_site || int(p.size()) >= count) continue;
          const int s = int(rng() & 1u);
          const double r = 0.5 * scene.species[std::size_t(s)].diameter_m;
          p.add(x, y, z - (r_site - r), r, s, scene.species[std::size_t(s)].density_kg_m3);
        }
      }
    }
  }
  return p;
}

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string lmp_command(int ranks) {
  std::string launcher =
      ranks > 1 ? "mpirun --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " "
                : "";
  return "OMP_NUM_THREADS=1 " + launcher +
         "lmp -in in.scincus -log log.lammps -screen none -nocite";
}

// "Loop time of T on P procs for S steps with A atoms" and "C% CPU use with P MPI tasks" from
// log.lammps (the last run): wall seconds of the loop and CPU-seconds of all ranks in it.
bool loop_time(const std::filesystem::path& log, double& seconds, double& cpu_seconds, long& steps,
               long& atoms) {
  std::ifstream in(log);
  std::string line;
  const std::regex re(
      R"(Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms)");
  const std::regex cpu_re(R"(([0-9.]+)% CPU use with (\d+) MPI tasks)");
  bool found = false;
  int procs = 1;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, re)) {
      seconds = std::stod(m[1]);
      procs = std::stoi(m[2]);
      steps = std::stol(m[3]);
      atoms = std::stol(m[4]);
      cpu_seconds = seconds * procs;
      found = true;
    } else if (found && std::regex_search(line, m, cpu_re)) {
      cpu_seconds = seconds * procs * std::stod(m[1]) / 100.0;
    }
  }
  return found;
}

double process_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// A LAMMPS "custom" dump with columns id type radius x y z, back into grains.
dem::Particles read_dump(const std::filesystem::path& path, const dem::Scene& scene) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.rfind("ITEM: ATOMS", 0) != 0) {
  }
  struct Row {
    long id;
    int type;
    double r, x, y, z;
  };
  std::vector<Row> rows;
  Row row{};
  while (in >> row.id >> row.type >> row.r >> row.x >> row.y >> row.z) rows.push_back(row);
  std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.id < b.id; });
  dem::Particles p;
  for (const auto& r : rows) {
    const auto& sp = scene.species[std::size_t(r.type - 1)];
    p.add(r.x, r.y, r.z, r.r, r.type - 1, sp.density_kg_m3);
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int grains = 20000;
  std::int64_t steps = 1000, settle_steps = 3000;
  std::filesystem::path out = std::filesystem::temp_directory_path() / "scincus_bench_lammps";
  bool run_scincus = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return std::string(i + 1 < argc ? argv[++i] : ""); };
    if (a == "--grains")
      grains = std::stoi(next());
    else if (a == "--steps")
      steps = std::stoll(next());
    else if (a == "--settle-steps")
      settle_steps = std::stoll(next());
    else if (a == "--out")
      out = next();
    else if (a == "--no-scincus")
      run_scincus = false;
    else {
      std::cerr
          << "usage: bench_dem_lammps [--grains N] [--steps N] [--settle-steps N] [--out DIR] "
             "[--no-scincus]\n";
      return 2;
    }
  }
  const dem::Scene scene = dem::parse_scene(kScene, "bench_dense_bed.toml");
  std::filesystem::create_directories(out);

  // 1. Settle the lattice in LAMMPS (1 rank)...d read the bed back.
  const auto settle_dir = out / "settle";
  {
    dem::LammpsExportOptions o;
    o.steps = settle_steps;
    o.scene_label = "bench_dense_bed.toml (settling)";
    dem::LammpsDeck deck = dem::make_lammps_deck(scene, lattice(scene, grains, 1), o);
    const auto at = deck.input.find("\nprint ");
    deck.input.insert(at + 1,
                      "write_dump all custom settled.dump id type radius x y z modify sort id\n");
    dem::write_lammps_deck(settle_dir, deck, kScene);
    std::printf("settling %d grains for %lld steps in LAMMPS (1 rank)...\n", deck.grains,
                (long long)settle_steps);
    std::fflush(stdout);
    if (shell("cd '" + settle_dir.string() + "' && " + lmp_command(1)) != 0) {
      std::cerr << "bench_dem_lammps: settling run failed; see " << settle_dir << "/log.lammps\n";
      return 1;
    }
  }
  dem::Particles bed = read_dump(settle_dir / "settled.dump", scene);
  // The dump has no velocities: the timed runs start from rest on the settled bed.
  std::printf("bed: %zu grains, surface at %.4g m\n", bed.size(), dem::bed_surface_z(bed));

  {
    std::ifstream log(settle_dir / "log.lammps"), load("/proc/loadavg");
    std::string version, avg;
    std::getline(log, version);
    std::getline(load, avg);
    std::printf("%s; scincus %s; load average before timing: %s\n", version.c_str(),
                scincus::core::kVersion, avg.c_str());
  }
  // 2. LAMMPS on 1 and 2 ranks.
  const dem::LammpsDeck deck = [&] {
    dem::LammpsExportOptions o;
    o.steps = steps;
    o.scene_label = "bench_dense_bed.toml";
    return dem::make_lammps_deck(scene, bed, o);
  }();
  std::printf("dt = %.4g s, %lld steps, contact hertz + coulomb + rotation, walls, gravity\n",
              deck.dt_s, (long long)steps);
  std::printf("%-28s %10s %10s %18s %18s\n", "engine", "wall_s", "cpu_s", "per wall second",
              "per CPU-second");
  for (int ranks : {1, 2}) {
    const auto dir = out / ("lammps_np" + std::to_string(ranks));
    dem::write_lammps_deck(dir, deck, kScene);
    if (shell("cd '" + dir.string() + "' && " + lmp_command(ranks)) != 0) {
      std::cerr << "bench_dem_lammps: LAMMPS run failed; see " << dir << "/log.lammps\n";
      return 1;
    }
    double t = 0.0, cpu = 0.0;
    long s = 0, n = 0;
    if (!loop_time(dir / "log.lammps", t, cpu, s, n)) return 1;
    std::printf("%-28s %10.3f %10.3f %18.4g %18.4g\n",
                ("LAMMPS, " + std::to_string(ranks) + " MPI rank(s)").c_str(), t, cpu,
                double(n) * double(s) / t, double(n) * double(s) / cpu);
    std::fflush(stdout);
  }

  // 3. scincus on 1 and 2 threads.
  if (run_scincus) {
    for (int threads : {1, 2}) {
      dem::RunOptions options;
      options.steps = steps;
      options.threads = threads;
      // CPU time of the whole run_scene_on (engine set-up and first neighbour build included).
      const double cpu0 = process_cpu_s();
      const dem::RunResult r = dem::run_scene_on(scene, bed, options);
      const double cpu = process_cpu_s() - cpu0;
      std::printf("%-28s %10.3f %10.3f %18.4g %18.4g   (%lld neighbour builds)\n",
                  ("scincus, " + std::to_string(threads) + " thread(s)").c_str(), r.wall_s, cpu,
                  r.particle_steps_per_s, double(r.particles) * double(steps) / cpu,
                  static_cast<long long>(r.neighbour_builds));
      std::fflush(stdout);
    }
  }
  return 0;
}
