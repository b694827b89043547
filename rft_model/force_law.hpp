#pragma once
// Resistive force laws: the force per unit area on a body element as a function of the direction of
// its velocity relative to its axis (granular media, speed independent) or of the velocity itself
// (the low-Reynolds-number reference law). docs/REFERENCE.md §3.
//
// An element with headward unit tangent t̂ and left normal n̂ = ẑ × t̂ moves at u = u_t t̂ + u_n n̂; ψ
// is the angle between u and the axis, sin ψ = |u_n|/|u|, cos ψ = |u_t|/|u|. The laws, in the first
// quadrant (ψ ∈ [0°, 90°]):
//   seed:     F⊥ = C_S sin β0, tan β0 = γ sin ψ;              F∥ = C_F cos ψ + C_L (1 − sin ψ)
//   friction: F⊥ = C_S sin β0 + C_F sin ψ;                    F∥ as seed
// Both components oppose their velocity component, which extends the law to all quadrants. Written
// in u_t, u_n instead of ψ the signed forces are
//   f_n = −C_S γ u_n / √(|u|² + γ² u_n²)  [− C_F u_n / |u|]
//   f_t = −C_F u_t / |u| − C_L u_t |u_t| / (|u| (|u| + |u_n|))     (1 − sin ψ = u_t² / (|u|(|u| +
//   |u_n|)))
// which has no atan and no division by u_t or u_n: smooth through ψ = 0° (u_n → 0: f_n → 0
// linearly) and continuous with a continuous first derivative through ψ = 90° (u_t → 0: f_t → 0). A
// zero velocity gives zero force. The depth factor is linear: coefficients scale by depth /
// reference depth (granular drag rises nearly linearly with depth, docs/REFERENCE.md §4).
//   low_reynolds: f_t = −c_∥ u_t, f_n = −c_⊥ u_n (force per unit area ∝ speed; slender-body RFT in
//   a viscous fluid, c_⊥/c_∥ ≈ 2), the reference medium.
#include <cmath>
#include <filesystem>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace scincus::rft {

enum class ForceLaw { seed, friction, low_reynolds };

inline std::string_view to_string(ForceLaw law) {
  switch (law) {
    case ForceLaw::seed:
      return "seed";
    case ForceLaw::friction:
      return "friction";
    case ForceLaw::low_reynolds:
      return "low_reynolds";
  }
  return "seed";
}
inline bool parse(std::string_view text, ForceLaw& law) {
  if (text == "seed")
    law = ForceLaw::seed;
  else if (text == "friction")
    law = ForceLaw::friction;
  else if (text == "low_reynolds" || text == "low-reynolds")
    law = ForceLaw::low_reynolds;
  else
    return false;
  return true;
}

// A medium: its force law, the coefficients, and where they come from. Coefficients are per unit
// area at reference_depth_m (granular: Pa; low-Reynolds: Pa·s/m).
struct Medium {
  std::string name = "unnamed";
  std::string source;  // provenance of the coefficients, printed with every result
  ForceLaw law = ForceLaw::seed;
  double c_s = 0.0, c_f = 0.0, c_l = 0.0, gamma = 0.0;  // granular laws
  double c_perp = 0.0, c_par = 0.0;                     // low-Reynolds law
  double reference_depth_m = 0.076;
  double depth_m = 0.076;

  template <class V>
  void visit(V& v) {
    v("name", name, "medium name");
    v("source", source, "where the coefficients come from");
    v("law", law, "seed | friction | low_reynolds");
    v("c_s", c_s, "C_S, Pa at the reference depth (granular)");
    v("c_f", c_f, "C_F, Pa (granular)");
    v("c_l", c_l, "C_L, Pa (granular)");
    v("gamma", gamma, "gamma, dimensionless (granular)");
    v("c_perp", c_perp, "normal drag coefficient, Pa s/m (low_reynolds)");
    v("c_par", c_par, "tangential drag coefficient, Pa s/m (low_reynolds)");
    v("reference_depth_m", reference_depth_m, "depth at which the coefficients hold, m");
    v("depth_m", depth_m, "depth of the swimmer, m (linear depth factor, granular laws)");
  }

  bool granular() const { return law != ForceLaw::low_reynolds; }
  // Depth factor applied to every granular coefficient (1 for the low-Reynolds law).
  double depth_factor() const { return granular() ? depth_m / reference_depth_m : 1.0; }
  // The same medium with every coefficient multiplied by factor (a property test: η and phases
  // do not change, torque and power scale).
  Medium scaled(double factor) const;
};

// Checks coefficients and depths; InputError naming the field (file may be empty).
void validate(const Medium& medium, const std::string& file = "");

// Reads a medium TOML file (see rft_model/media/); InputError naming file, line and key for a
// syntax error, an unknown key, a missing coefficient or an invalid value.
Medium load_medium(const std::filesystem::path& path);
// The medium as TOML text (what `fit-forcelaw --out` writes).
std::string medium_to_toml(const Medium& medium);
// The shipped placeholder (rft_model/media/placeholder_glass_3mm.toml, same numbers; a test checks
// they agree). Its coefficient ratios are an assumption, not published values.
Medium placeholder_medium();
// The low-Reynolds reference medium, c_⊥/c_∥ = 2.
Medium low_reynolds_medium();
// 3 mm glass calibrated by scincus's own DEM (rft_model/media/glass_3mm_dem.toml, same numbers; a
// test checks they agree): the seed law fitted to the side drag per length of rods at 7.6 cm depth,
// their end faces cancelled by differencing two lengths (docs/rft_model.md).
// The default medium of `scincus rft`.
Medium glass_3mm_dem_medium();
// A medium by name or file: "" or "glass_3mm_dem" → glass_3mm_dem_medium(); "placeholder" →
// placeholder_medium() (the assumed ratios, kept as a named assumption); anything else is read
// as a TOML file with load_medium.
Medium named_medium(const std::string& name_or_file);

// Coefficients with the depth factor applied, in the form the kernels take.
template <class T>
struct LawCoefficients {
  T c_s{}, c_f{}, c_l{}, gamma{}, c_perp{}, c_par{};
};
LawCoefficients<double> effective_coefficients(const Medium& medium);

// Signed force per unit area (f_t along t̂, f_n along n̂) on an element moving at (u_t, u_n).
// Templated so that Ceres Jets can differentiate it with respect to coefficients or velocities.
template <class T>
inline Eigen::Matrix<T, 2, 1> element_force(ForceLaw law, const LawCoefficients<T>& c, const T& u_t,
                                            const T& u_n) {
  using std::abs;
  using std::sqrt;
  Eigen::Matrix<T, 2, 1> f;
  if (law == ForceLaw::low_reynolds) {
    f << -c.c_par * u_t, -c.c_perp * u_n;
    return f;
  }
  const T speed2 = u_t * u_t + u_n * u_n;
  if (!(speed2 > T(0.0))) {  // zero velocity: zero force (the direction is undefined)
    f << T(0.0), T(0.0);
    return f;
  }
  const T speed = sqrt(speed2);
  T f_n = -c.c_s * c.gamma * u_n / sqrt(speed2 + c.gamma * c.gamma * u_n * u_n);
  if (law == ForceLaw::friction) f_n -= c.c_f * u_n / speed;
  const T f_t = -c.c_f * u_t / speed - c.c_l * u_t * abs(u_t) / (speed * (speed + abs(u_n)));
  f << f_t, f_n;
  return f;
}

// Magnitudes F⊥(ψ), F∥(ψ) in the first quadrant (ψ in radians), the form drag tables are written
// in.
template <class T>
inline Eigen::Matrix<T, 2, 1> law_magnitudes(ForceLaw law, const LawCoefficients<T>& c,
                                             const T& psi) {
  using std::cos;
  using std::sin;
  const Eigen::Matrix<T, 2, 1> f = element_force(law, c, T(cos(psi)), T(sin(psi)));
  Eigen::Matrix<T, 2, 1> magnitudes;
  magnitudes << -f(1), -f(0);  // (F⊥, F∥)
  return magnitudes;
}

}  // namespace scincus::rft
