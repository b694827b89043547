# In-process tests of the analyze/batch pipeline (analysis/); the CLI smoke tests that run the
# executable are in analyze_cli_test.cpp.
scincus_add_test(analysis_tests NO_EXECUTABLE
  SOURCES output_folder_test.cpp pipeline_test.cpp model_lags_test.cpp coherent_trial_test.cpp
  DEPENDS scincus_analysis scincus_test_support)

# CLI smoke tests: `scincus analyze` / `batch` as a user runs them (the executable).
scincus_add_test(analyze_cli_tests
  SOURCES analyze_cli_test.cpp
  DEPENDS scincus_core scincus_report scincus_test_support ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
