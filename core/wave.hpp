#pragma once
// Travelling-wave parameters of a midline y = A sin(2π/λ (x + v_w t)), each with its standard error.
#include <cmath>
#include <limits>

namespace scincus::core {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();  // standard error; NaN when not estimated
};

struct WaveParameters {
  Estimate amplitude_m;     // A
  Estimate lambda_m;        // λ
  Estimate f_hz;            // f
  Estimate v_w_m_s;         // wave speed λ f, relative to the body
  Estimate v_x_m_s;         // forward speed of the animal in the lab frame
  Estimate eta;             // wave efficiency v_x / v_w
  Estimate a_over_lambda;   // A / λ
  double r2 = std::numeric_limits<double>::quiet_NaN();  // coefficient of determination, all frames
  int frames = 0;
  int markers = 0;
};

}  // namespace scincus::core
