#pragma once
// How an engine's solve, fit or run ended, one spelling for every engine: tracking's wave fit and
// video tracking (poor_fit: requested markers missing), each EMG channel's detection (poor_fit: a
// flat channel), a DEM run (poor_fit: contacts not resolved), the RFT solve and sweep, the
// force-law fit. Results carry `termination` and a `message` in words, and files and --json print
// to_string(termination).
#include <string_view>

namespace scincus::core {

enum class Termination {
  converged,      // the answer, to the requested tolerance
  not_converged,  // the iterations stopped before the tolerance was met
  no_root,        // the equations have no solution in the searched range (RFT: no steady speed)
  poor_fit,       // converged, but the model does not describe the data (wave fit: R² too low)
};

inline std::string_view to_string(Termination termination) {
  switch (termination) {
    case Termination::converged:
      return "converged";
    case Termination::not_converged:
      return "not_converged";
    case Termination::no_root:
      return "no_root";
    case Termination::poor_fit:
      return "poor_fit";
  }
  return "unknown";
}

}  // namespace scincus::core
