#pragma once
// Fitting a granular force law to a drag table: ψ (deg), F⊥, F∥ (force per unit area), optionally
// the depth of each row. This is how a lab's rod-drag measurements, or the DEM rod-drag runs,
// become a medium. Least squares over both components with Ceres (automatic derivatives), standard
// errors from ceres::Covariance scaled by the residual variance.
//
// DRAG.csv:
//   # units: psi_deg=deg, f_perp=Pa, f_par=Pa, depth_m=m     (optional; forces in Pa, kPa, N/m2,
//   N/cm2) psi_deg,f_perp,f_par[,depth_m] 0,1.2e3,2.6e3
//   ...
#include <filesystem>
#include <string>
#include <vector>

#include "core/termination.hpp"
#include "core/wave.hpp"
#include "rft_model/force_law.hpp"

namespace scincus::rft {

struct DragRow {
  double psi_deg = 0.0, f_perp_pa = 0.0, f_par_pa = 0.0;
  double depth_m = 0.0;  // 0 when the table has no depth column
};

struct DragTable {
  std::string source;  // file name, for messages and the medium's provenance
  std::vector<DragRow> rows;
  bool has_depth = false;
  std::string units_line;  // the `# units:` comment as written, if any
};

// Reads DRAG.csv; InputError naming file, line and column for a malformed row, a missing column,
// ψ outside [0°, 90°], a non-finite value or an unknown force unit.
DragTable read_drag_table(const std::filesystem::path& path);

// Residual of one row: model − measured, both components. The parameters are
// p = (C_S, C_F, F∥(0) = C_F + C_L, γ), not C_L itself: with that change of variables the only
// physical bound on C_L — F∥(ψ) = C_F cos ψ + C_L (1 − sin ψ) ≥ 0 over ψ ∈ [0°, 90°] — is the
// pair of simple bounds C_F ≥ 0 and F∥(0) ≥ 0 (F∥ ≥ 0 near 90° needs C_F ≥ 0, since 1 − sin ψ
// vanishes to second order there; and (1 − sin ψ)/cos ψ ≤ 1 makes C_F + C_L ≥ 0 enough for a
// negative C_L). C_L itself may be negative, as fits of this law in grains often are.
struct DragResidual {
  ForceLaw law = ForceLaw::seed;
  double psi_rad = 0.0, f_perp = 0.0, f_par = 0.0, depth_factor = 1.0;

  template <class T>
  bool operator()(const T* p, T* residual) const {
    const LawCoefficients<T> c{p[0], p[1], p[2] - p[1], p[3], T(0.0), T(0.0)};
    const Eigen::Matrix<T, 2, 1> m = law_magnitudes(law, c, T(psi_rad));
    residual[0] = T(depth_factor) * m(0) - T(f_perp);
    residual[1] = T(depth_factor) * m(1) - T(f_par);
    return true;
  }
};

struct ForceLawFit {
  Medium medium;                        // the fitted medium (coefficients at reference_depth_m)
  core::Estimate c_s, c_f, c_l, gamma;  // C_L's SE from the covariance of C_F and F∥(0)
  // Bounds the optimum touches ("c_f >= 0", "c_f + c_l >= 0", ...); empty when it is interior.
  // At a bound the standard errors are those of the local quadratic model, not an interval.
  std::vector<std::string> active_bounds;
  double rms_residual_pa = 0.0;  // root mean square over both components of all rows
  int rows = 0;
  int iterations = 0;
  // Always converged in a returned fit: fit_force_law throws SolveError otherwise.
  core::Termination termination = core::Termination::converged;
  std::string message;  // Ceres's report, never empty
};

// Fits the seed or friction law: C_S ≥ 0, γ > 0, C_F ≥ 0 and C_L free down to F∥(0) = C_F + C_L
// ≥ 0 (F∥ ≥ 0 at every angle; see DragResidual). The start is solved, not guessed: C_F and C_L by
// linear least squares on the F∥ rows (F∥ is linear in them and independent of C_S and γ), then
// per γ on a logarithmic grid C_S by linear least squares on the F⊥ rows, keeping the best γ.
// The reference depth is the mean depth of the rows (or the
// medium default when the table has none); rows at other depths scale by the linear depth factor.
// SolveError when the fit does not converge or the table has fewer rows than needed.
ForceLawFit fit_force_law(const DragTable& table, ForceLaw law);

}  // namespace scincus::rft
