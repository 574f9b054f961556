include(GoogleTest)

# Where tests find the project's data and the shared recorded clouds (skipped loudly if absent).
set(PRIMGRASP_DATA_DIR ${PRIMGRASP_SOURCE_ROOT}/data)
get_filename_component(PRIMGRASP_SHARED_DIR ${PRIMGRASP_SOURCE_ROOT}/../shared ABSOLUTE)

add_library(primgrasp_test_common INTERFACE)
target_include_directories(primgrasp_test_common INTERFACE ${PRIMGRASP_SOURCE_ROOT})
target_link_libraries(primgrasp_test_common INTERFACE GTest::gtest GTest::gmock GTest::gtest_main
                      Eigen3::Eigen)
target_compile_definitions(primgrasp_test_common INTERFACE
  PRIMGRASP_DATA_DIR="${PRIMGRASP_DATA_DIR}"
  PRIMGRASP_SHARED_DIR="${PRIMGRASP_SHARED_DIR}"
  PRIMGRASP_BINARY="$<TARGET_FILE:primgrasp>")

# primgrasp_test(NAME SOURCES... LIBS libs...). Each test carries its module's folder name as a
# ctest label, so `ctest -L 'perception|planning'` runs those modules' tests, and the target
# tests_MODULE builds them alone (scripts/fuzz.sh --test builds tests_perception tests_planning).
function(primgrasp_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE primgrasp_test_common ${T_LIBS})
  get_filename_component(module ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${module})
  if(NOT TARGET tests_${module})
    add_custom_target(tests_${module})
  endif()
  add_dependencies(tests_${module} ${name})
endfunction()

add_subdirectory(model)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(planning)
add_subdirectory(physics)
add_subdirectory(pipeline)
add_subdirectory(app)
add_subdirectory(viz)
add_subdirectory(perception)
add_subdirectory(sim)
add_subdirectory(batch)
# The installed package is consumed by a plain build: not under the sanitizers, whose runtime the
# consumer would not link.
if(NOT PRIMGRASP_SANITIZE)
  add_subdirectory(install)
endif()
if(PRIMGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
