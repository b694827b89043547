#pragma once
// tracking's accuracy-versus-time sweeps (for `scincus bench accuracy`):
//   - marker localization: RMS position error of each method and band-pass size on synthetic
//     frames (CNR 5), against the positions the renderer drew, with the CPU time per marker of the
//     whole detection (preparation, candidates, sub-pixel localization);
//   - wave fit: the worst relative error of A, λ and f against the solver tolerance, on marker
//     tracks of a known body wave with Gaussian noise, with the CPU time per fit.
#include "core/accuracy.hpp"

namespace scincus::tracking {

core::AccuracySweep localization_accuracy_sweep(bool quick);
// The same on textured, vignetted frames, with a plain DoG + weighted-centroid reference row.
core::AccuracySweep textured_localization_accuracy_sweep(bool quick);
core::AccuracySweep wave_fit_accuracy_sweep(bool quick);

}  // namespace scincus::tracking
