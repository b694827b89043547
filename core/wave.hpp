#pragma once
// Travelling-wave parameters of a midline y = A sin(2π/λ (x + v_w t)), each with its standard
// error. Fields are listed once, in visit_fields (core/record_fields.hpp): the /kinematics
// attributes, the
// --json keys, kinematics.csv, the report's table and the terminal lines all come from it.
#include <cmath>
#include <limits>

#include "core/record_fields.hpp"

namespace scincus::core {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();  // standard error; NaN when not estimated
};

struct WaveParameters {
  Estimate amplitude_m;    // A
  Estimate lambda_m;       // λ
  Estimate f_hz;           // f
  Estimate v_w_m_s;        // wave speed λ f, relative to the body
  Estimate v_x_m_s;        // forward speed of the animal in the lab frame
  Estimate eta;            // wave efficiency v_x / v_w
  Estimate a_over_lambda;  // A / λ
  double r2 = std::numeric_limits<double>::quiet_NaN();  // coefficient of determination, all frames
  int frames = 0;
  int markers = 0;

  // An Estimate is stored as `key` and `key_se`; --json gives `json_key` and `json_key_se`.
  template <class Visitor>
  static void visit_fields(Visitor&& v) {
    using W = WaveParameters;
    v(FieldInfo{.key = "A_m",
                .unit = "m",
                .doc = "amplitude",
                .attribute = "amplitude_m",
                .shown = {"A_mm", "A", "A", "mm", 1e3}},
      &W::amplitude_m);
    v(FieldInfo{.key = "lambda_m",
                .unit = "m",
                .doc = "wavelength",
                .shown = {"lambda_mm", "lambda", "λ", "mm", 1e3}},
      &W::lambda_m);
    v(FieldInfo{.key = "f_hz", .unit = "Hz", .doc = "frequency", .shown = {"f_hz", "f", "f", "Hz"}},
      &W::f_hz);
    v(FieldInfo{.key = "v_w_m_s",
                .unit = "m/s",
                .doc = "wave speed relative to the body",
                .shown = {"v_w_mm_s", "v_w", "v_w", "mm/s", 1e3}},
      &W::v_w_m_s);
    v(FieldInfo{.key = "v_x_m_s",
                .unit = "m/s",
                .doc = "forward speed in the lab frame",
                .shown = {"v_x_mm_s", "v_x", "v_x", "mm/s", 1e3}},
      &W::v_x_m_s);
    v(FieldInfo{.key = "eta",
                .unit = "1",
                .doc = "wave efficiency v_x / v_w",
                .shown = {"eta", "eta", "η", ""}},
      &W::eta);
    v(FieldInfo{.key = "a_over_lambda",
                .unit = "1",
                .doc = "A / lambda",
                .shown = {"a_over_lambda", "A_over_lambda", "A / λ", ""}},
      &W::a_over_lambda);
    v(FieldInfo{.key = "r2",
                .unit = "1",
                .doc = "coefficient of determination, all frames",
                .shown = {"r2", "r2", "R²", ""}},
      &W::r2);
    v(FieldInfo{.key = "frames", .doc = "frames fitted", .shown = {"frames"}}, &W::frames);
    v(FieldInfo{.key = "markers", .doc = "markers fitted", .shown = {"markers"}}, &W::markers);
  }
};

}  // namespace scincus::core
