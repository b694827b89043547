# Google Benchmark micro-benchmarks and accuracy-versus-time drivers, one executable per module.
function(scincus_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} benchmark::benchmark scincus_build_flags)
endfunction()

scincus_add_bench(bench_core SOURCES core_bench.cpp DEPENDS scincus_core)
foreach(module IN ITEMS tracking emg rft_model dem neuromech report analysis)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND TARGET scincus_${module})
    add_subdirectory(${module})
  endif()
endforeach()
