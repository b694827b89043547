#pragma once
// Sweeps of the self-propulsion solve over one parameter (A/λ by default), with the optimum of the
// speed located by a smooth fit, as labs plot η and speed against A/λ.
#include <optional>
#include <string>
#include <vector>

#include "rft_model/self_propulsion.hpp"

namespace scincus::rft {

enum class SweepParameter { a_over_lambda, xi, head_drag };
std::string_view to_string(SweepParameter parameter);
bool parse(std::string_view text, SweepParameter& parameter);  // "a-over-lambda", "xi", "head-drag"

struct SweepRow {
  double value = 0.0;
  Termination termination = Termination::not_converged;
  std::optional<double> eta, speed_bl_per_cycle;  // absent where no root was found
  std::string message;
};

struct Sweep {
  SweepParameter parameter = SweepParameter::a_over_lambda;
  std::vector<SweepRow> rows;
  // The speed's maximum: the vertex of the parabola through the largest grid value and its two
  // neighbours (exact for a locally quadratic peak; error O(h²) in the grid step otherwise).
  std::optional<double> peak_value, peak_speed_bl_per_cycle;
  bool peak_at_edge = false;  // the largest speed sits at an end of the range: no interior peak
  std::string peak_message;
  // Contiguous ranges of the parameter where no forward speed balances the thrust.
  std::vector<std::pair<double, double>> no_root_ranges;
  double elapsed_s = 0.0;
};

// steps ≥ 2 values from `from` to `to` inclusive. InputError for a bad range.
Sweep run_sweep(const Medium& medium, const Body& body, const WaveSpec& wave,
                const PropulsionOptions& options, SweepParameter parameter, double from, double to,
                int steps);

}  // namespace scincus::rft
