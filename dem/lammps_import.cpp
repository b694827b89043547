// Reading LAMMPS's outputs of an exported deck back into scincus's run file and drag table.
#include "dem/lammps_import.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/atomic_output.hpp"
#include "core/config.hpp"
#include "core/error.hpp"

namespace scincus::dem {
namespace {

template <class T>
T required(const toml::table& t, const std::string& key, const std::string& file) {
  const auto v = t[key].value<T>();
  if (!v) throw core::InputError(file, key, "(missing)", "the value export-lammps wrote");
  return *v;
}

std::string lammps_version(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line;
  if (in && std::getline(in, line) && line.rfind("LAMMPS (", 0) == 0) return line;
  return {};
}

}  // namespace

SeriesMean block_mean(const std::vector<double>& times_s, const std::vector<double>& values,
                      double from_s, int blocks) {
  std::vector<double> v;
  for (std::size_t i = 0; i < values.size() && i < times_s.size(); ++i) {
    if (times_s[i] >= from_s) v.push_back(values[i]);
  }
  SeriesMean m;
  m.samples = int(v.size());
  if (v.empty()) return m;
  double sum = 0.0;
  for (double x : v) sum += x;
  m.mean = sum / double(v.size());
  const int nb = std::min<int>(blocks, int(v.size()));
  m.blocks = nb;
  if (nb < 2) return m;
  // Equal consecutive blocks (the remainder spread over the first ones).
  std::vector<double> means;
  std::size_t start = 0;
  for (int b = 0; b < nb; ++b) {
    const std::size_t len =
        v.size() / std::size_t(nb) + (std::size_t(b) < v.size() % std::size_t(nb) ? 1 : 0);
    double s = 0.0;
    for (std::size_t i = start; i < start + len; ++i) s += v[i];
    means.push_back(s / double(len));
    start += len;
  }
  double mm = 0.0;
  for (double x : means) mm += x;
  mm /= double(nb);
  double var = 0.0;
  for (double x : means) var += (x - mm) * (x - mm);
  var /= double(nb - 1);
  m.standard_error = std::sqrt(var / double(nb));
  return m;
}

SeriesMean paired_block_difference(const std::vector<double>& times_a, const std::vector<double>& a,
                                   const std::vector<double>& times_b, const std::vector<double>& b,
                                   double from_s, int blocks) {
  SeriesMean m;
  if (times_a.empty() || times_b.empty() || blocks < 1) return m;
  const double end = std::min(times_a.back(), times_b.back());
  if (!(end > from_s)) return m;
  const double width = (end - from_s) / blocks;
  // Mean of one series over window k (the last window includes its end).
  auto window_mean = [&](const std::vector<double>& t, const std::vector<double>& v, int k,
                         int& count) {
    const double lo = from_s + k * width, hi = k + 1 == blocks ? end : lo + width;
    double sum = 0.0;
    count = 0;
    for (std::size_t i = 0; i < t.size() && i < v.size(); ++i) {
      if (t[i] >= lo && (t[i] < hi || (k + 1 == blocks && t[i] <= hi))) {
        sum += v[i];
        ++count;
      }
    }
    return count > 0 ? sum / count : 0.0;
  };
  std::vector<double> d;
  for (int k = 0; k < blocks; ++k) {
    int na = 0, nb = 0;
    const double ma = window_mean(times_a, a, k, na), mb = window_mean(times_b, b, k, nb);
    if (na == 0 || nb == 0) continue;
    d.push_back(ma - mb);
    m.samples += na;
  }
  m.blocks = int(d.size());
  if (d.empty()) return m;
  for (double x : d) m.mean += x;
  m.mean /= double(d.size());
  if (d.size() < 2) return m;
  double var = 0.0;
  for (double x : d) var += (x - m.mean) * (x - m.mean);
  var /= double(d.size() - 1);
  m.standard_error = std::sqrt(var / double(d.size()));
  return m;
}

void read_ave_time_file(const std::filesystem::path& path, double dt_s,
                        std::vector<double>& times_s, std::vector<Vec3>& forces_n) {
  std::ifstream in(path);
  if (!in) {
    throw core::InputError(path.string(), "file", path.string(),
                           "the force file the deck's fix ave/time writes (did lmp run in this "
                           "folder?)");
  }
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    double step = 0.0;
    Vec3 f;
    if (!(row >> step >> f.x >> f.y >> f.z) || !std::isfinite(f.x) || !std::isfinite(f.y) ||
        !std::isfinite(f.z)) {
      throw core::InputError(path.string(), "line " + std::to_string(line_no), line,
                             "a row 'step fx fy fz' of finite numbers");
    }
    times_s.push_back(step * dt_s);
    forces_n.push_back(f);
  }
  if (times_s.empty()) {
    throw core::InputError(path.string(), "rows", "0", "at least one force sample");
  }
}

LammpsRun read_lammps_run(const std::filesystem::path& dir) {
  const auto manifest_path = dir / "scincus_lammps.toml";
  if (!std::filesystem::is_regular_file(manifest_path)) {
    throw core::InputError(dir.string(), "scincus_lammps.toml", manifest_path.string(),
                           "a folder written by scincus dem export-lammps");
  }
  const std::string mfile = manifest_path.string();
  const toml::table m = core::load_toml(manifest_path);
  LammpsRun run;
  const auto scene_file = dir / required<std::string>(m, "scene", mfile);
  run.scene = load_scene(scene_file);
  RunResult& r = run.result;
  r.dt_s = required<double>(m, "dt_s", mfile);
  r.collision_time_s = required<double>(m, "collision_time_s", mfile);
  r.steps = required<std::int64_t>(m, "steps", mfile);
  r.particles = int(required<std::int64_t>(m, "grains", mfile));
  r.removed_for_intruders = int(required<std::int64_t>(m, "removed_for_intruders", mfile));
  r.surface_z_m = required<double>(m, "surface_z_m", mfile);
  r.effects = {"lammps"};
  run.lammps_version = lammps_version(dir / "log.lammps");
  const double duration = double(r.steps) * r.dt_s;
  if (const auto* rods = m["rod"].as_array()) {
    for (const auto& node : *rods) {
      const auto* t = node.as_table();
      if (!t) throw core::InputError(mfile, "rod", "(not a table)", "[[rod]] tables");
      IntruderSummary s;
      s.name = required<std::string>(*t, "name", mfile);
      s.psi_deg = required<double>(*t, "psi_deg", mfile);
      s.area_m2 = required<double>(*t, "area_m2", mfile);
      const auto* axis = (*t)["axis"].as_array();
      if (!axis || axis->size() != 3) {
        throw core::InputError(mfile, "rod.axis", "(missing)", "three numbers");
      }
      s.axis = {axis->get(0)->value<double>().value_or(0.0),
                axis->get(1)->value<double>().value_or(0.0),
                axis->get(2)->value<double>().value_or(0.0)};
      read_ave_time_file(dir / required<std::string>(*t, "file", mfile), r.dt_s, s.times_s,
                         s.forces_n);
      // The same window `scincus dem run` averages over: the second half of the run.
      Vec3 sum;
      int count = 0;
      for (std::size_t i = 0; i < s.times_s.size(); ++i) {
        if (s.times_s[i] < 0.5 * duration) continue;
        sum = sum + s.forces_n[i];
        ++count;
      }
      s.mean_force_n = count ? (1.0 / count) * sum : Vec3{};
      r.intruders.push_back(std::move(s));
    }
  }
  return run;
}

void write_lammps_import(const LammpsRun& run, const std::filesystem::path& out) {
  const std::string ext = out.extension().string();
  if (ext == ".h5" || ext == ".hdf5") {
    write_run(out, run.scene, run.result);
    return;
  }
  if (ext != ".csv") {
    throw core::InputError(out.string(), "--out", out.string(),
                           "a .h5 run file or a .csv drag table");
  }
  if (run.result.intruders.empty()) {
    throw core::InputError(out.string(), "--out", out.string(),
                           "a run with a rod (this scene has no [[intruder]]) for a drag table");
  }
  CalibrateResult table;
  table.runs = 1;
  table.area_m2 = run.result.intruders.front().area_m2;
  for (std::size_t k = 0; k < run.result.intruders.size(); ++k) {
    const double depth = k < run.scene.intruders.size() ? run.scene.intruders[k].depth_m : 0.0;
    table.rows.push_back(drag_components(run.result.intruders[k], depth));
  }
  write_drag_table(out, table);
}

}  // namespace scincus::dem
