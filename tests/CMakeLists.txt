# Test support shared by every suite: running the executable, temporary folders, shared data.
add_library(scincus_test_support INTERFACE)
target_include_directories(scincus_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(scincus_test_support INTERFACE
  SCINCUS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

foreach(suite IN ITEMS core apps tracking emg rft_model dem neuromech report)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt
     AND (suite STREQUAL "apps" OR TARGET scincus_${suite}))
    add_subdirectory(${suite})
  endif()
endforeach()
