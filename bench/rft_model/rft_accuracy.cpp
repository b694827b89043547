// Accuracy and comparison driver behind docs/rft_model.md.
//   rft_accuracy convergence   error of η and of the phase lag at 0.7 SVL against elements × phases
//                              (recoil on, default body), with the time per solve
//   rft_accuracy compare       the placeholder medium's numbers beside the seed's (REFERENCE.md §3)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "rft_model/self_propulsion.hpp"
#include "rft_model/sweep.hpp"

namespace {
using namespace scincus::rft;

double seconds_per_solve(const Medium& m, const Body& b, const WaveSpec& w,
                         const PropulsionOptions& o, Propulsion* out) {
  int repeats = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  do {
    *out = solve_propulsion(m, b, w, o);
    ++repeats;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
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
              "|d lag| cyc", "ms/solve");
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

int compare() {
  const Medium m = placeholder_medium();
  std::printf("# medium: %s (%s law)\n# %s\n", m.name.c_str(),
              std::string(to_string(m.law)).c_str(), m.source.c_str());
  for (bool recoil : {false, true}) {
    PropulsionOptions o;
    o.recoil = recoil;
    std::printf("\n## recoil %s (64 elements x 64 phases)\n", recoil ? "on" : "off");
    for (auto [label, head, seed] :
         {std::tuple{"flat plate", 1.0, 0.19}, std::tuple{"30% plate", 0.3, 0.21}}) {
      Body body;
      body.head_drag = head;
      const Sweep s =
          run_sweep(m, body, WaveSpec{}, o, SweepParameter::a_over_lambda, 0.05, 0.6, 56);
      std::printf("peak A/lambda, %-10s head: %.4f (speed %.4f BL/cycle)   seed %.2f\n", label,
                  s.peak_value.value_or(NAN), s.peak_speed_bl_per_cycle.value_or(NAN), seed);
    }
    for (double head : {0.0, 0.3, 1.0}) {
      Body body;
      body.head_drag = head;
      WaveSpec w;
      w.a_over_lambda = 0.2;
      const Propulsion p = solve_propulsion(m, body, w, o);
      std::printf("eta at A/lambda 0.2, head drag %.1f: %.4f (speed %.4f BL/cycle)   animal ~0.5\n",
                  head, p.eta, p.speed_bl_per_cycle);
    }
    WaveSpec w;
    w.a_over_lambda = 0.22;
    w.xi = 1.0;
    const Propulsion p = solve_propulsion(m, Body{}, w, o);
    std::printf("v_torque/v_curvature at A/lambda 0.22, xi 1 (head 0.3): %.3f   seed ~2\n",
                p.v_torque_over_v_curvature);
    for (const auto& q : p.positions) {
      std::printf("   s = %.1f SVL: onset %.4f, offset %.4f, lag %+.4f cycles (left side)\n",
                  q.s_svl, q.left.onset_phase.value_or(NAN), q.left.offset_phase.value_or(NAN),
                  q.left.phase_lag.value_or(NAN));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "convergence") return convergence();
  if (mode == "compare") return compare();
  std::fprintf(stderr, "usage: rft_accuracy convergence|compare\n");
  return 2;
}
