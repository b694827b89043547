#pragma once
// Bracketing root finding (Brent's method) for the steady forward speed, and a scan that finds the
// bracket. Brent combines bisection (always safe) with secant and inverse quadratic steps (fast
// near a simple root); Brent, "Algorithms for Minimization without Derivatives", ch. 4.
#include <cmath>
#include <utility>

namespace scincus::rft {

struct RootResult {
  bool found = false;
  double x = 0.0, f = 0.0;
  double f_low = 0.0, f_high = 0.0;  // the function at the ends of the search range
  int iterations = 0;
};

// Brent on [a, b] with f(a), f(b) of opposite signs (or one of them zero).
template <class F>
RootResult brent(F&& f, double a, double b, double fa, double fb, double f_tolerance,
                 int max_iterations) {
  RootResult r;
  r.found = true;
  if (fa == 0.0) return {true, a, 0.0, fa, fb, 0};
  if (fb == 0.0) return {true, b, 0.0, fa, fb, 0};
  double c = a, fc = fa, d = b - a, e = d;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    r.iterations = iteration;
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double x_tolerance = 4e-16 * std::abs(b) + 1e-15;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= x_tolerance || std::abs(fb) <= f_tolerance) break;
    if (std::abs(e) >= x_tolerance && std::abs(fa) > std::abs(fb)) {
      double p, q;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qq = fa / fc, rr = fb / fc;
        p = s * (2.0 * m * qq * (qq - rr) - (b - a) * (rr - 1.0));
        q = (qq - 1.0) * (rr - 1.0) * (s - 1.0);
      }
      if (p > 0.0)
        q = -q;
      else
        p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(x_tolerance * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > x_tolerance ? d : (m > 0 ? x_tolerance : -x_tolerance);
    fb = f(b);
  }
  r.x = b;
  r.f = fb;
  return r;
}

// Scans down from `high` in steps of `step` for the first sign change of f from negative (at the
// upper end) to non-negative, then refines it with Brent. Not found when f(high) > 0 or f stays
// negative down to `low`: the caller reports that range as having no root.
template <class F>
RootResult find_root_bracketed(F&& f, double low, double high, double step, double f_tolerance,
                               int max_iterations) {
  double b = high, fb = f(b);
  RootResult none;
  none.f_high = fb;
  if (fb == 0.0) return {true, b, 0.0, fb, fb, 0};
  if (fb > 0.0) {
    none.f_low = f(low);
    return none;
  }
  while (b > low) {
    const double a = std::max(low, b - step);
    const double fa = f(a);
    if (fa >= 0.0) {
      RootResult r = brent(f, a, b, fa, fb, f_tolerance, max_iterations);
      r.f_high = none.f_high;
      r.f_low = fa;
      return r;
    }
    b = a;
    fb = fa;
  }
  none.f_low = fb;
  return none;
}

}  // namespace scincus::rft
