#pragma once
// rft_model's accuracy-versus-time sweep (for `scincus bench accuracy`): the error of η against
// the quadrature settings (elements × Gauss points along the body, phases over the cycle), with
// the CPU time per solve. Reference: the same solve on a much finer grid.
#include "core/accuracy.hpp"

namespace scincus::rft {

// quick: a coarser reference and fewer settings (seconds instead of a minute).
core::AccuracySweep quadrature_accuracy_sweep(bool quick);

}  // namespace scincus::rft
