if(NOT TARGET scincus_neuromech)
  return()
endif()
scincus_add_test(neuromech_tests
  SOURCES phase_lags_test.cpp wave_speeds_test.cpp pooling_test.cpp
  DEPENDS scincus_neuromech scincus_test_support)

# End-to-end tests of `scincus analyze` / `batch` (run the executable; need the engines it wires).
if(TARGET scincus_report AND TARGET scincus_tracking AND TARGET scincus_emg AND TARGET scincus_rft_model)
  scincus_add_test(analyze_e2e_tests
    SOURCES analyze_e2e_test.cpp
    DEPENDS scincus_core scincus_report scincus_test_support ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
endif()
