scincus_add_module(neuromech
  SOURCES cycles.cpp events.cpp phase_lags.cpp phase_plan.cpp kinematic_fields.cpp regression.cpp wave_speeds.cpp pooling.cpp
  DEPENDS scincus_core)
