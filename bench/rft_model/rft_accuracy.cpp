// Accuracy and comparison driver behind docs/rft_model.md.
//   rft_accuracy convergence   error of η and of the phase lag at 0.7 SVL against elements × phases
//                              (recoil on, default body), with the time per solve
//   rft_accuracy compare       the placeholder's, the shipped glass_3mm_dem's and the reduced-bed
//                              DEM medium's numbers beside the seed's (docs/REFERENCE.md §3), as
//                              markdown tables
#include <cmath>
#include <cstdio>
#include <ctime>
#include <optional>
#include <string>
#include <tuple>

#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"

namespace {
using namespace scincus::rft;

// CPU seconds per solve (process CPU time: robust to other load on a shared machine).
double seconds_per_solve(const Medium& m, const Body& b, const WaveSpec& w,
                         const PropulsionOptions& o, Propulsion* out) {
  int repeats = 0;
  const std::clock_t start = std::clock();
  double elapsed = 0.0;
  do {
    *out = solve_propulsion(m, b, w, o);
    ++repeats;
    elapsed = double(std::clock() - start) / CLOCKS_PER_SEC;
  } while (elapsed < 0.2 && repeats < 200);
  return elapsed / repeats;
}

int convergence() {
  const Medium m = placeholder_medium();
  const Body body;  // default: uniform, 30 % head drag
  WaveSpec w;
  w.a_over_lambda = 0.22;
  PropulsionOptions ref_options;
  ref_options.recoil = true;
  ref_options.elements = 1024;
  ref_options.gauss_points = 2;
  ref_options.phases = 1024;
  const Propulsion ref = solve_propulsion(m, body, w, ref_options);
  const double ref_lag = *ref.positions[2].left.phase_lag;
  std::printf(
      "# reference: 1024 elements x 2 Gauss points, 1024 phases, recoil: eta = %.10f, "
      "lag(0.7 SVL, left) = %.8f cycles\n",
      ref.eta, ref_lag);
  std::printf("%8s %6s %7s %12s %12s %12s\n", "elements", "gauss", "phases", "|d eta|",
              "|d lag| cyc", "CPU ms/solve");
  for (int gauss : {1, 2}) {
    for (int elements : {8, 16, 32, 64, 128}) {
      for (int phases : {16, 32, 64, 128}) {
        PropulsionOptions o;
        o.recoil = true;
        o.elements = elements;
        o.gauss_points = gauss;
        o.phases = phases;
        Propulsion p;
        const double t = seconds_per_solve(m, body, w, o, &p);
        std::printf("%8d %6d %7d %12.3e %12.3e %12.3f\n", elements, gauss, phases,
                    std::abs(p.eta - ref.eta), std::abs(*p.positions[2].left.phase_lag - ref_lag),
                    1e3 * t);
      }
    }
  }
  return 0;
}

// "n/a (why)" when a number is absent, else the value and its difference from the seed's.
std::string versus(std::optional<double> value, double seed, const std::string& why) {
  if (!value || !std::isfinite(*value)) return "n/a (" + why + ")";
  char text[96];
  std::snprintf(text, sizeof text, "%.3f (%+.3f, %+.0f %%)", *value, *value - seed,
                100.0 * (*value / seed - 1.0));
  return text;
}

std::optional<double> converged(const Propulsion& p, double value) {
  if (p.termination != Termination::converged) return std::nullopt;
  return value;
}

// The comparison for one medium, as markdown rows: quantity | seed | no recoil | recoil.
void compare_medium(const Medium& m) {
  std::printf("\n### %s (%s law)\n%s\n\n", m.name.c_str(), std::string(to_string(m.law)).c_str(),
              m.source.c_str());
  std::printf("| quantity | seed (docs/REFERENCE.md 3) | no recoil | recoil |\n|---|---|---|---|\n");
  for (auto [label, head, seed] : {std::tuple{"peak A/lambda, flat-plate head", 1.0, 0.19},
                                   std::tuple{"peak A/lambda, 30 % head drag", 0.3, 0.21}}) {
    std::string cells[2];
    for (bool recoil : {false, true}) {
      PropulsionOptions o;
      o.recoil = recoil;
      Body body;
      body.head_drag = head;
      const Sweep s =
          run_sweep(m, body, WaveSpec{}, o, SweepParameter::a_over_lambda, 0.05, 0.6, 56);
      int missing = 0;
      for (const SweepRow& row : s.rows) missing += row.speed_bl_per_cycle ? 0 : 1;
      std::string why = s.peak_at_edge ? "largest speed at the range edge or beside a row "
                                         "without a converged solve"
                                       : "no peak";
      std::optional<double> peak;
      if (s.peak_value && !s.peak_at_edge) peak = s.peak_value;
      cells[recoil] = versus(peak, seed, why);
      if (peak) {
        char extra[64];
        std::snprintf(extra, sizeof extra, ", %.3f BL/cycle", s.peak_speed_bl_per_cycle.value());
        cells[recoil] += extra;
      }
      if (missing > 0) cells[recoil] += "; " + std::to_string(missing) + "/56 rows unsolved";
    }
    std::printf("| %s | %.2f | %s | %s |\n", label, seed, cells[0].c_str(), cells[1].c_str());
  }
  {
    std::string cells[2];
    for (bool recoil : {false, true}) {
      PropulsionOptions o;
      o.recoil = recoil;
      WaveSpec w;
      w.a_over_lambda = 0.2;
      const Propulsion p = solve_propulsion(m, Body{}, w, o);  // default head drag 0.3
      cells[recoil] = versus(converged(p, p.eta), 0.5, std::string(to_string(p.termination)));
    }
    std::printf("| eta at A/lambda = 0.2 (head drag 0.3) | animal ~0.5 | %s | %s |\n",
                cells[0].c_str(), cells[1].c_str());
  }
  {
    std::string cells[2];
    for (bool recoil : {false, true}) {
      PropulsionOptions o;
      o.recoil = recoil;
      WaveSpec w;
      w.a_over_lambda = 0.22;
      w.xi = 1.0;
      const Propulsion p = solve_propulsion(m, Body{}, w, o);
      cells[recoil] = versus(converged(p, p.v_torque_over_v_curvature), 2.0,
                             std::string(to_string(p.termination)));
    }
    std::printf("| v_torque/v_curvature, A/lambda = 0.22, xi = 1 | ~2 | %s | %s |\n",
                cells[0].c_str(), cells[1].c_str());
  }
}

// The placeholder, the shipped DEM-calibrated glass_3mm_dem and the earlier reduced-bed DEM medium
// beside the seed's numbers. Nothing is tuned: the media are the shipped ones.
int compare(const std::string& source_dir) {
  std::printf(
      "# defaults: 32 elements x 2 Gauss points, 64 phases; sweeps A/lambda 0.05-0.6 in 56 "
      "steps, peak from the parabola through the largest speed and its neighbours\n");
  compare_medium(placeholder_medium());
  compare_medium(glass_3mm_dem_medium());
  compare_medium(load_medium(source_dir + "/rft_model/media/dem_glass_3mm_reduced.toml"));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "convergence") return convergence();
  if (mode == "compare") return compare(argc > 2 ? argv[2] : SCINCUS_SOURCE_DIR);
  std::fprintf(stderr, "usage: rft_accuracy convergence | compare [SOURCE_DIR]\n");
  return 2;
}
