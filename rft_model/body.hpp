#pragma once
// The swimmer's body and wave: a square cross-section of width b(s) (uniform or tapered toward the
// tail), a head that may add plate drag, and the travelling wave on the inextensible body (λ
// follows from L, A/λ and ξ through core::BodyWave).
#include <string>

namespace scincus::rft {

struct Body {
  double length_m = 0.10;    // L, snout to tail tip (seed: about 10 cm)
  double width_m = 0.016;    // b, side of the square cross-section (seed rod: 16 mm)
  double taper_start = 1.0;  // fraction of L where a linear taper to the tail begins (1: uniform)
  double tail_width_fraction = 1.0;  // b(L) / b
  double head_drag = 0.3;         // head drag as a fraction of a flat plate b×b (0 none, 1 plate;
                                  // seed: 30 % for a tapered head)
  double density_kg_m3 = 1100.0;  // for the mass in the cost of transport (an assumption)

  template <class V>
  void visit(V& v) {
    v("length_m", length_m, "body length L, m");
    v("width_m", width_m, "width b of the square cross-section, m");
    v("taper_start", taper_start, "fraction of L where a linear taper begins (1: uniform)");
    v("tail_width_fraction", tail_width_fraction, "b at the tail tip over b");
    v("head_drag", head_drag, "head drag as a fraction of a flat plate b x b (0 none, 1 plate)");
    v("density_kg_m3", density_kg_m3, "body density for the mass, kg/m^3");
  }

  double width_at(double s_m) const;
  double mass_kg() const;  // density × ∫ b(s)² ds
};

struct WaveSpec {
  double a_over_lambda = 0.2;  // A/λ
  double xi = 1.0;             // number of waves on the body
  double f_hz = 2.0;           // undulation frequency (η and speed per cycle do not depend on it)
  bool mirror = false;         // the mirrored wave y → −y (a symmetry test)

  template <class V>
  void visit(V& v) {
    v("a_over_lambda", a_over_lambda, "wave amplitude over wavelength");
    v("xi", xi, "number of waves on the body");
    v("f_hz", f_hz, "undulation frequency, Hz");
    v("mirror", mirror, "mirror the wave (y -> -y)");
  }
};

// InputError naming the field for a non-finite or out-of-range value.
void validate(const Body& body);
void validate(const WaveSpec& wave);

}  // namespace scincus::rft
