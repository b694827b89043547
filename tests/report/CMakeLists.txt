if(NOT TARGET scincus_report)
  return()
endif()
# OpenCV's image decoder is used by the tests only (to check that figures are not blank); the
# report module itself depends on core alone.
scincus_add_test(report_tests
  SOURCES accuracy_page_test.cpp burst_csv_test.cpp figures_test.cpp html_test.cpp
  DEPENDS scincus_report scincus_test_support ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})
