#pragma once
// What accuracy costs: one module's accuracy-versus-time sweep as a value. Each engine measures
// its own numerical settings against a reference it names (an analytic solution, a constructed
// ground truth, a much finer run of the same method); `scincus bench accuracy` collects the sweeps
// into docs/ACCURACY.md with one log–log figure per module.
#include <ctime>
#include <limits>
#include <string>
#include <vector>

namespace scincus::core {

struct AccuracyPoint {
  std::string setting;                                      // e.g. "centroid, band-pass σ 1.7 px"
  double error = std::numeric_limits<double>::quiet_NaN();  // in AccuracySweep::error_label's unit
  double cost = std::numeric_limits<double>::quiet_NaN();   // in AccuracySweep::cost_label's unit
  bool is_default = false;                                  // the setting scincus uses by default
};

struct AccuracySweep {
  std::string module;       // folder name: "tracking", "emg", …
  std::string title;        // what is swept, e.g. "marker localization"
  std::string error_label;  // axis label with unit, e.g. "RMS position error (px)"
  std::string cost_label;   // axis label with unit, e.g. "CPU µs per marker"
  std::string reference;    // what the error is measured against, in one sentence
  std::string details;      // the docs page with the full tables, e.g. "tracking.md"
  std::vector<AccuracyPoint> points;
};

// CPU time of the calling thread, s: robust to other load on a shared machine, unlike wall time.
inline double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return double(now.tv_sec) + 1e-9 * double(now.tv_nsec);
}

}  // namespace scincus::core
