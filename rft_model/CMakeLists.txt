scincus_add_module(rft_model
  SOURCES force_law.cpp body.cpp sampling.cpp wrench_kernel.cpp self_propulsion.cpp
          propulsion_outputs.cpp forcelaw_fit.cpp sweep.cpp accuracy_sweep.cpp
  DEPENDS scincus_core Ceres::ceres Eigen3::Eigen)
