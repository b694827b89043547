scincus_add_test(apps_tests
  SOURCES cli_test.cpp write_failure_test.cpp refusals_test.cpp track_field_cli_test.cpp
  DEPENDS scincus_core scincus_test_support)
