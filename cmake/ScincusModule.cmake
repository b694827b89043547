# Warnings and sanitizer flags shared by every target of the project.
add_library(scincus_build_flags INTERFACE)
target_compile_options(scincus_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
if(SCINCUS_SANITIZE)
  target_compile_options(scincus_build_flags INTERFACE -O1 -g -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(scincus_build_flags INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(scincus_build_flags INTERFACE SCINCUS_SANITIZED=1)
endif()

# scincus_add_module(<folder> SOURCES ... DEPENDS ...)
# Defines the library target scincus_<folder>; headers are included as "<folder>/<name>.hpp".
function(scincus_add_module folder)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target scincus_${folder})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE scincus_build_flags)
endfunction()

# scincus_add_test(<name> [NO_EXECUTABLE] SOURCES ... DEPENDS ... [SYSTEM_INCLUDES ...]): a GoogleTest executable
# registered with CTest. Suites run the scincus executable unless marked NO_EXECUTABLE, which lets
# a library suite build without every module (e.g. SCINCUS_TARGETS=core_tests scripts/build.sh).
function(scincus_add_test name)
  cmake_parse_arguments(ARG "NO_EXECUTABLE" "" "SOURCES;DEPENDS;SYSTEM_INCLUDES" ${ARGN})
  if(NOT ARG_NO_EXECUTABLE AND NOT TARGET scincus)
    message(STATUS "${name} not built: it runs the scincus executable (a subset build has none)")
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPENDS} GTest::gtest_main GTest::gmock scincus_build_flags)
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${name} SYSTEM PRIVATE ${ARG_SYSTEM_INCLUDES})
  endif()
  target_compile_definitions(${name} PRIVATE
    SCINCUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SCINCUS_EXECUTABLE="$<$<TARGET_EXISTS:scincus>:$<TARGET_FILE:scincus>>"
    SCINCUS_TEST_CACHE_DIR="${PROJECT_BINARY_DIR}/test-cache")
  if(NOT ARG_NO_EXECUTABLE)
    add_dependencies(${name} scincus)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SCINCUS_TEST=1")
endfunction()
