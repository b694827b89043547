#pragma once
// Reference solution of one head-on contact, independent of the DEM engine: the contact ODE
//   m_eff δ'' = −F_n(δ, δ'),  F_n = max(0, k δ^{3/2} + G_n δ' δ^{1/2})  (δ' > 0 approaching)
// integrated with classical RK4 at a step of t_c / 20000 and the exit (δ back to 0) located by
// linear interpolation of the last step. Accuracy: RK4 error ~ (h/t_c)^4 is far below 1e-8; the
// non-smooth √δ near δ = 0 limits it to about h/t_c ~ 1e-5 relative.
#include <cmath>

namespace scincus::reference {

struct ContactOutcome {
  double restitution = 0.0;  // exit speed over impact speed
  double duration_s = 0.0;   // time from touch to separation
  double max_overlap_m = 0.0;
};

inline ContactOutcome hertz_contact(double m_eff, double k, double g_n, double impact_speed) {
  auto accel = [&](double d, double v) {
    if (d <= 0.0) return 0.0;
    const double f = (k * d + g_n * v) * std::sqrt(d);
    return f > 0.0 ? -f / m_eff : 0.0;
  };
  // Undamped collision time sets the step.
  const double d_max = std::pow(5.0 * m_eff * impact_speed * impact_speed / (4.0 * k), 0.4);
  const double h = 3.0 * d_max / impact_speed / 20000.0;
  double d = 0.0, v = impact_speed, t = 0.0;
  ContactOutcome out;
  while (true) {
    const double k1d = v, k1v = accel(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = accel(d + h * k3d, v + h * k3v);
    const double d_new = d + h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double v_new = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    out.max_overlap_m = std::max(out.max_overlap_m, d_new);
    if (d_new <= 0.0 && t > 0.0) {
      const double frac = d / (d - d_new);
      out.duration_s = t + frac * h;
      out.restitution = -(v + frac * (v_new - v)) / impact_speed;
      return out;
    }
    d = d_new;
    v = v_new;
    t += h;
  }
}

}  // namespace scincus::reference
