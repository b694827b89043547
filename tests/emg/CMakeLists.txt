scincus_add_test(emg_tests NO_EXECUTABLE
  SOURCES filters_test.cpp spectra_test.cpp detect_test.cpp readers_test.cpp real_data_test.cpp
          hum_test.cpp independent_accuracy_test.cpp edge_refinement_test.cpp
          ramped_accuracy_test.cpp hysteresis_test.cpp long_window_test.cpp
          low_frequency_burst_test.cpp
  DEPENDS scincus_emg scincus_test_support)
scincus_add_test(emg_cli_tests
  SOURCES cli_test.cpp
  DEPENDS scincus_emg scincus_test_support)
