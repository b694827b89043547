#pragma once
// Self-propelled swimming by resistive force theory: the forward speed at which the medium's forces
// on the undulating body balance, the internal torque τ(s,t) the body must produce, and from it the
// predicted muscle activation per side and position.
//
// Solve skeleton (effects chosen once, at set-up; docs/CONTRIBUTING.md "Effects"):
//   kinematics  sample the inextensible body (core::BodyWave) at elements × phases nodes
//   effects     HeadDrag (if head_drag > 0), Recoil (if options.recoil)
//   steady      Brent on v_x: cycle-mean net thrust = 0 (rigid motion forward only)
//   Recoil      per phase, Newton on surge, sway and yaw rate: net force and torque = 0; where
//               it stalls, globalized fallbacks (phase_balance.hpp), counted in the result
//   outputs     η, speed, power, torque field (tail side, checked against the head side),
//               activation per side, onsets/offsets/lags per position, v_torque / v_curvature
#include <optional>
#include <string>
#include <vector>

#include "core/field.hpp"
#include "core/termination.hpp"
#include "rft_model/body.hpp"
#include "rft_model/force_law.hpp"
#include "rft_model/sampling.hpp"  // sample_body

namespace scincus::rft {

struct PropulsionOptions {
  int elements = 32;         // elements along the body; see docs/rft_model.md (convergence):
  int gauss_points = 2;      // Gauss–Legendre nodes per element; 32 × 2 = 64 nodes is the knee
                             // (50× smaller η error than 64 × 1 at the same cost)
  int phases = 64;           // samples over one cycle (periodic trapezoid)
  bool recoil = false;       // effect: solve surge, sway and yaw rate per phase too
  double tolerance = 1e-10;  // on net force, relative to the force on a body moving broadside
  double eta_min = -1.0;     // search range of η = v_x / v_w for the forward-speed root
  double eta_max = 1.0;
  int max_iterations = 100;  // per root (Brent) or per phase (Newton)
  std::vector<double> positions_svl = {0.3, 0.5, 0.7, 0.9, 1.1};  // where onsets are predicted
  double svl_over_length = 0.6;  // SVL / L (an assumption; labs record both)

  template <class V>
  void visit(V& v) {
    v("elements", elements, "elements along the body");
    v("gauss_points", gauss_points, "Gauss-Legendre nodes per element");
    v("phases", phases, "samples over one cycle (periodic trapezoid)");
    v("recoil", recoil, "solve surge, sway and yaw rate per phase");
    v("tolerance", tolerance, "net force tolerance relative to the broadside force");
    v("eta_min", eta_min, "lower end of the eta search range");
    v("eta_max", eta_max, "upper end of the eta search range");
    v("max_iterations", max_iterations, "iterations per root or per phase");
    v("positions_svl", positions_svl, "positions of predicted onsets, SVL");
    v("svl_over_length", svl_over_length, "SVL over body length");
  }
};
void validate(const PropulsionOptions& options);
// What a solve (or one value of a sweep) holds: phases × nodes samples of the body, the torque at
// the positions, the force kernel; estimated before any is allocated. InputError naming elements
// or phases (whichever is further above its default), the estimate and the limit
// (core/memory_budget.hpp, --max-memory) when it does not fit. validate() calls it.
void require_memory(const PropulsionOptions& options);

// converged, no_root (no steady speed in the bracket) or not_converged (core/termination.hpp).
using core::Termination;
using core::to_string;

// Predicted activation of one side at one position: the side is active while the torque shortens
// it.
struct SideTiming {
  std::optional<double> onset_phase;  // cycles in [0, 1) from t = 0
  std::optional<double> offset_phase;
  std::optional<double> phase_lag;  // core::phase_lag_cycles, cycles in (−0.5, 0.5]
  double max_convex_phase = 0.0;    // phase of maximal convexity of this side at s
};

struct PositionPrediction {
  double s_svl = 0.0;
  double s_m = 0.0;
  SideTiming left, right;
};

struct Propulsion {
  Termination termination = Termination::not_converged;
  std::string message;              // never empty: what happened
  double eta = 0.0;                 // v̄_x / v_w
  double speed_bl_per_cycle = 0.0;  // η λ / L
  double lambda_over_length = 0.0;  // λ / L
  double lambda_m = 0.0;
  double v_x_m_s = 0.0;            // mean forward speed
  double v_w_m_s = 0.0;            // wave speed λ f
  double power_w = 0.0;            // mean mechanical power delivered to the medium
  double cost_of_transport = 0.0;  // P / (m g v̄_x); NaN when v̄_x ≤ 0
  double mass_kg = 0.0;
  double v_torque_over_v_curvature = 0.0;  // NaN when the torque has no travelling onset
  core::Field torque;          // τ(s,t), tail side, N·m, core::kTorqueSign; element boundaries
  core::Field torque_head;     // the same from the head side (agrees when balanced)
  double side_mismatch = 0.0;  // max |τ_tail − τ_head| / max |τ_tail|
  std::vector<PositionPrediction> positions;
  // Recoil: per phase, surge v_x(t), sway v_y(t) (m/s) and yaw rate (rad/s) about the centroid,
  // and the largest remaining |net force| / broadside force and |net torque| / (broadside · L).
  std::vector<double> surge_m_s, sway_m_s, yaw_rate_rad_s;
  double max_force_residual = 0.0;
  double max_torque_residual = 0.0;
  // Phases where Newton (continued from the previous phases, then polished) stalled and the
  // fallbacks of phase_balance.hpp ran: continuation from solved neighbours in both directions,
  // the steady motion, and last the bounded multi-start (fixed seed), with the starts it tried.
  int recoil_fallback_phases = 0;
  int recoil_multistart_phases = 0;
  int recoil_multistart_starts = 0;
  int iterations = 0;
  int force_evaluations = 0;  // sweeps over all nodes of one phase (residual and Jacobian: one)
};

// Throws InputError for invalid inputs; a missing root is reported in the result (termination).
Propulsion solve_propulsion(const Medium& medium, const Body& body, const WaveSpec& wave,
                            const PropulsionOptions& options = {});

// Mean net forward force over a cycle, N, for a body moving at constant v_x with no recoil (the
// function whose root is the steady speed; exposed for tests and benches).
double mean_thrust(const Medium& medium, const Body& body, const WaveSpec& wave,
                   const PropulsionOptions& options, double v_x_m_s);

}  // namespace scincus::rft
