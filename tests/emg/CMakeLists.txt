scincus_add_test(emg_tests
  SOURCES filters_test.cpp spectra_test.cpp detect_test.cpp readers_test.cpp real_data_test.cpp
          cli_test.cpp
  DEPENDS scincus_emg scincus_test_support)
