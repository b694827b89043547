if(NOT TARGET scincus_neuromech)
  return()
endif()
# Library suites: no executable needed, so they build in a subset (SCINCUS_ONLY="core;neuromech").
scincus_add_test(neuromech_tests NO_EXECUTABLE
  SOURCES phase_lags_test.cpp wave_speeds_test.cpp pooling_test.cpp
  DEPENDS scincus_neuromech scincus_test_support)
# Convexity timing and phase lags from marker tracks: the curvature estimators are tracking's.
if(TARGET scincus_tracking)
  scincus_add_test(convexity_tests NO_EXECUTABLE
    SOURCES convexity_timing_test.cpp phase_lag_pipeline_test.cpp
    DEPENDS scincus_neuromech scincus_tracking scincus_test_support)
endif()
