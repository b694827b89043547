scincus_add_test(core_tests NO_EXECUTABLE
  SOURCES body_wave_test.cpp trial_file_test.cpp atomic_output_test.cpp atomic_directory_test.cpp settings_test.cpp progress_test.cpp
          error_source_test.cpp checked_parse_test.cpp memory_budget_test.cpp
          record_fields_test.cpp
  DEPENDS scincus_core scincus_test_support)
