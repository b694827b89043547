#include "rft_model/body.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace scincus::rft {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) throw core::InputError("", field, core::format_value(value), rule);
}

}  // namespace

double Body::width_at(double s_m) const {
  const double start = taper_start * length_m;
  if (s_m <= start || taper_start >= 1.0) return width_m;
  const double u = std::min(1.0, (s_m - start) / (length_m - start));
  return width_m * (1.0 + u * (tail_width_fraction - 1.0));
}

double Body::mass_kg() const {
  // ∫ b² ds, exact for the piecewise-linear width (Simpson on each linear piece).
  const double start = std::min(taper_start, 1.0) * length_m;
  const double b0 = width_m, b1 = width_m * tail_width_fraction;
  const double taper_length = length_m - start;
  const double taper_integral = taper_length * (b0 * b0 + b0 * b1 + b1 * b1) / 3.0;
  return density_kg_m3 * (start * b0 * b0 + taper_integral);
}

void validate(const Body& b) {
  require(std::isfinite(b.length_m) && b.length_m > 0.0, "length_m", b.length_m,
          "must be finite and > 0");
  require(std::isfinite(b.width_m) && b.width_m > 0.0, "width_m", b.width_m,
          "must be finite and > 0");
  require(std::isfinite(b.taper_start) && b.taper_start >= 0.0 && b.taper_start <= 1.0,
          "taper_start", b.taper_start, "must be in [0, 1]");
  require(std::isfinite(b.tail_width_fraction) && b.tail_width_fraction > 0.0 &&
              b.tail_width_fraction <= 1.0,
          "tail_width_fraction", b.tail_width_fraction, "must be in (0, 1]");
  require(std::isfinite(b.head_drag) && b.head_drag >= 0.0, "head_drag", b.head_drag,
          "must be none, plate or a finite fraction >= 0");
  require(std::isfinite(b.density_kg_m3) && b.density_kg_m3 > 0.0, "density_kg_m3", b.density_kg_m3,
          "must be finite and > 0");
}

void validate(const WaveSpec& w) {
  require(std::isfinite(w.a_over_lambda) && w.a_over_lambda >= 0.0, "a_over_lambda",
          w.a_over_lambda, "must be finite and >= 0");
  require(w.a_over_lambda <= 2.0, "a_over_lambda", w.a_over_lambda,
          "must be <= 2 (beyond that the body is a folded zigzag)");
  require(std::isfinite(w.xi) && w.xi > 0.0, "xi", w.xi, "must be finite and > 0");
  require(std::isfinite(w.f_hz) && w.f_hz > 0.0, "f_hz", w.f_hz, "must be finite and > 0");
}

}  // namespace scincus::rft
