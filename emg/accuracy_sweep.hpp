#pragma once
// emg's accuracy-versus-time sweep (for `scincus bench accuracy`): median onset error of each
// detector at several SNRs on synthetic records with known bursts, with the CPU time of the whole
// pipeline (filters, envelope, detection, metrics). Reference: the generator's burst onsets.
#include "core/accuracy.hpp"

namespace scincus::emg {

// quick: a shorter record (seconds instead of a minute of CPU).
core::AccuracySweep detector_accuracy_sweep(bool quick);

}  // namespace scincus::emg
