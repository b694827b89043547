file(GLOB SCINCUS_TRACKING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT SCINCUS_TRACKING_TESTS OR NOT TARGET scincus_tracking)
  return()
endif()
scincus_add_test(tracking_tests
  SOURCES ${SCINCUS_TRACKING_TESTS}
  DEPENDS scincus_tracking scincus_test_support)
