#pragma once
// Internal to rft_model/: the outputs pass of solve_propulsion (rft_model/self_propulsion.cpp),
// in its own file to keep both short. Not included outside rft_model/.
#include <vector>

#include <Eigen/Dense>

#include "rft_model/body.hpp"
#include "rft_model/sampling.hpp"
#include "rft_model/self_propulsion.hpp"
#include "rft_model/wrench_kernel.hpp"

namespace scincus::rft {

// Outputs from the solved motion. Returns, per phase, the net wrench (F_x, F_y, M) the final
// motion leaves, N and N·m: with recoil, the measured residual of the balance.
std::vector<Eigen::Vector3d> fill_outputs(const Sampling& g, WrenchKernel& kernel, const Body& body,
                                          const PropulsionOptions& o, Propulsion& result);

}  // namespace scincus::rft
