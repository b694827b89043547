#pragma once
// dem's accuracy-versus-time sweep (for `scincus bench accuracy`): the time step as a fraction of
// the Hertz collision time against the error of a head-on elastic collision of two 3 mm glass
// grains (maximum overlap and contact duration), with the CPU time per collision. Reference: the
// analytic Hertz solution (dem/contact.hpp).
#include "core/accuracy.hpp"

namespace scincus::dem {

core::AccuracySweep time_step_accuracy_sweep(bool quick);

}  // namespace scincus::dem
