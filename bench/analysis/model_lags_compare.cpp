// RFT and DEM predictions side by side on one body: the joint-torque field τ(s,t) of a DEM swimmer
// run and of the RFT solve of the same body, wave and glass, and the onset phase each predicts
// along the body (analysis::predict_lags_from_model, as `analyze` computes it).
//
//   bench_model_lags RUN.h5 OUT_DIR [svl_over_length=0.6] [medium=glass_3mm_dem]
//
// RUN.h5 is a `dem run` / `bench_dem_run run` file of a swimmer scene; the body (length, width,
// taper), A/λ, ξ and f are read from its /dem/settings/swimmer attributes. RFT solves that body
// with recoil and a flat-plate head (the DEM body's flat front face), at the DEM body's depth (the
// medium's linear depth factor). Positions are reported in body
// lengths and in SVL (svl_over_length, the sample trial's 0.6 by default).
//
// The DEM torque after the first half cycle (the grains' transient) is cut to whole cycles and
// averaged over them (analysis::periodic_part, as `analyze` does); its lag at each position pools
// both sides' onsets. The SE comes from the cycles one by one: each cycle's own periodic part
// gives a lag, and SE = circular SD over cycles / √cycles (dem_sd, dem_n). Writes
// OUT_DIR/model_lags.csv (s_over_l, s_svl, rft_lag, dem_lag, dem_sd, dem_n, dem_se) and
// OUT_DIR/torque_{rft,dem}.dat (t/T, s/L, τ/max|τ|, gnuplot blocks, at most ~200 times) and
// prints η of both. docs/figures/model_lags.gp draws them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "analysis/model_lags.hpp"
#include "core/body_wave.hpp"
#include "core/error.hpp"
#include "core/trial_file.hpp"
#include "neuromech/phase_lags.hpp"
#include "rft_model/body.hpp"
#include "rft_model/force_law.hpp"
#include "rft_model/self_propulsion.hpp"

namespace {

using namespace scincus;

double required(const core::Hdf5File& file, const char* name) {
  const auto value = file.read_double_attribute("/dem/settings/swimmer", name);
  if (!value) {
    throw core::InputError(file.name(), std::string("/dem/settings/swimmer@") + name, "missing",
                           "a swimmer run file");
  }
  return *value;
}

// The cycle windows start a rounding error early, so that a sample at a window's start is in it.
core::Field between(const core::Field& field, double t0, double t1) {
  return analysis::time_window(field, t0 - 1e-12, t1 - 1e-12);
}

// The lag at each curve position, both sides' cycles pooled.
std::vector<neuromech::CircularStats> lags_both_sides(const core::Field& torque,
                                                      const core::BodyWave& model,
                                                      analysis::ModelLagInput where) {
  std::vector<std::vector<double>> pooled(where.curve_positions_model_m.size());
  for (core::Side side : {core::Side::left, core::Side::right}) {
    where.curve_side = side;
    const auto lags = analysis::predict_lags_from_model(torque, model, where);
    for (std::size_t k = 0; k < lags.along_body.size() && k < pooled.size(); ++k) {
      for (const auto& c : lags.along_body[k].cycles) pooled[k].push_back(c.lag_cycles);
    }
  }
  std::vector<neuromech::CircularStats> out;
  for (const auto& cycles : pooled) out.push_back(neuromech::circular_stats(cycles));
  return out;
}

// √(mean over positions of the mean square over time).
double body_rms(const core::Field& field) {
  return std::sqrt(field.values.squaredNorm() / double(field.values.size()));
}

void write_torque(const std::filesystem::path& path, const core::Field& torque, double f_hz,
                  double length_m) {
  const double scale = std::max(torque.values.cwiseAbs().maxCoeff(), 1e-300);
  std::ofstream out(path);
  out << "# t/T (from the run's start) s/L tau/max|tau|\n";
  const int stride = std::max(1, torque.time_count() / 200);  // at most ~200 rows for the figure
  for (int i = 0; i < torque.time_count(); i += stride) {
    for (int j = 0; j < torque.position_count(); ++j) {
      out << torque.times_s[std::size_t(i)] * f_hz << ' '
          << torque.positions_s_m[std::size_t(j)] / length_m << ' ' << torque.values(i, j) / scale
          << '\n';
    }
    out << '\n';
  }
}

int run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_model_lags RUN.h5 OUT_DIR [svl_over_length] [medium]\n");
    return 2;
  }
  const std::filesystem::path run_file = argv[1], out_dir = argv[2];
  const double svl_over_length = argc > 3 ? std::stod(argv[3]) : 0.6;
  const std::string medium_name = argc > 4 ? argv[4] : "";
  std::filesystem::create_directories(out_dir);

  // ---- the DEM run: its torque after the first half cycle, and the body and wave it swam ----
  const core::Hdf5File file = core::open_trial(run_file);
  const double length_m = required(file, "length_m"), width_m = required(file, "width_m");
  const double a_over_lambda = required(file, "a_over_lambda"), xi = required(file, "xi");
  const double f_hz = required(file, "f_hz");
  const double ramp_cycles = required(file, "ramp_cycles");
  const double tail_ratio =
      file.read_double_attribute("/dem/settings/swimmer", "tail_width_ratio").value_or(1.0);
  const core::Field dem_torque_all = core::read_field(file, "/model/dem", "torque");
  const double settled_s = (ramp_cycles + 0.5) / f_hz;
  const int cycles = int(std::floor((dem_torque_all.times_s.back() - settled_s) * f_hz + 1e-6));
  if (cycles < 1) {
    throw core::InputError(run_file.string(), "/model/dem/times_s", "less than a settled cycle",
                           "a run of at least 1.5 cycles after the ramp");
  }
  const core::Field dem_torque = between(
      dem_torque_all, settled_s, settled_s + cycles / f_hz + 0.5 / dem_torque_all.time_count());
  const core::BodyWave model(length_m, a_over_lambda, xi, f_hz);

  // ---- RFT on the same body ----
  // At the DEM body's depth: the granular forces, and so the torque, scale with it.
  rft::Medium medium = rft::named_medium(medium_name);
  if (medium.granular()) medium.depth_m = required(file, "depth_m");
  rft::Body body;
  body.length_m = length_m;
  body.width_m = width_m;
  body.taper_start = 0.0;
  body.tail_width_fraction = tail_ratio;
  body.head_drag = 1.0;  // flat plate
  rft::WaveSpec spec;
  spec.a_over_lambda = a_over_lambda;
  spec.xi = xi;
  spec.f_hz = f_hz;
  rft::PropulsionOptions options;
  options.recoil = true;
  options.svl_over_length = svl_over_length;
  const rft::Propulsion rft_result = rft::solve_propulsion(medium, body, spec, options);
  if (rft_result.termination != rft::Termination::converged) {
    throw core::SolveError(run_file.string(), "rft", "not converged", rft_result.message);
  }

  // ---- lags along the body, both models, the same positions ----
  analysis::ModelLagInput where;
  where.animal_length_m = length_m;
  where.svl_m = svl_over_length * length_m;
  where.phase.bootstrap_resamples = 0;
  const double s0 = dem_torque.positions_s_m.front(), s1 = dem_torque.positions_s_m.back();
  const int n = 25;
  for (int k = 0; k < n; ++k) where.curve_positions_model_m.push_back(s0 + (s1 - s0) * k / (n - 1));
  const auto dem_lags = lags_both_sides(analysis::periodic_part(dem_torque, f_hz), model, where);
  const auto rft_lags = lags_both_sides(rft_result.torque, model, where);
  std::vector<std::vector<double>> per_cycle(static_cast<std::size_t>(n));
  for (int c = 0; c < cycles; ++c) {
    const double t0 = settled_s + c / f_hz;
    const auto one = between(dem_torque, t0, t0 + 1.0 / f_hz);
    const auto lags = lags_both_sides(analysis::periodic_part(one, f_hz), model, where);
    for (int k = 0; k < n; ++k) {
      if (lags[std::size_t(k)].n > 0)
        per_cycle[std::size_t(k)].push_back(lags[std::size_t(k)].mean);
    }
  }

  std::ofstream csv(out_dir / "model_lags.csv");
  csv << "s_over_l,s_svl,rft_lag,dem_lag,dem_sd,dem_n,dem_se\n";
  for (int k = 0; k < n; ++k) {
    const double s = where.curve_positions_model_m[std::size_t(k)];
    const auto spread = neuromech::circular_stats(per_cycle[std::size_t(k)]);
    const double se = spread.n > 1 ? spread.sd / std::sqrt(double(spread.n)) : NAN;
    csv << s / length_m << ',' << s / where.svl_m << ',' << rft_lags[std::size_t(k)].mean << ','
        << dem_lags[std::size_t(k)].mean << ',' << spread.sd << ',' << spread.n << ',' << se
        << '\n';
  }
  write_torque(out_dir / "torque_dem.dat", dem_torque, f_hz, length_m);
  write_torque(out_dir / "torque_rft.dat", rft_result.torque, f_hz, length_m);
  std::printf(
      "body %.3g m, A/lambda %.3g, xi %.3g, f %.3g Hz; DEM torque %d samples over %.2f cycles "
      "(%d whole), "
      "body RMS %.4g N m, max of the cycle average %.4g N m; RFT (%s at %.3g m) eta %.4f, torque "
      "max %.4g N m, body RMS %.4g N m\n",
      length_m, a_over_lambda, xi, f_hz, dem_torque.time_count(),
      (dem_torque.times_s.back() - dem_torque.times_s.front()) * f_hz, cycles, body_rms(dem_torque),
      analysis::periodic_part(dem_torque, f_hz).values.cwiseAbs().maxCoeff(), medium.name.c_str(),
      medium.depth_m, rft_result.eta, rft_result.torque.values.cwiseAbs().maxCoeff(),
      body_rms(rft_result.torque));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_model_lags: error: %s\n", e.what());
    return 1;
  }
}
