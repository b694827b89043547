file(GLOB SCINCUS_TRACKING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT SCINCUS_TRACKING_SOURCES)
  return()
endif()
scincus_add_module(tracking
  SOURCES ${SCINCUS_TRACKING_SOURCES}
  DEPENDS scincus_core ${OpenCV_LIBS} Ceres::ceres PkgConfig::FFTW3)
target_include_directories(scincus_tracking SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
