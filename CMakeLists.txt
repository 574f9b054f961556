cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: PCL's CMake config pulls in VTK, whose MPI target needs MPI::MPI_C.
project(primgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PRIMGRASP_WERROR "Treat compiler warnings as errors" OFF)
set(PRIMGRASP_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address;undefined")
option(PRIMGRASP_BUILD_TESTS "Build the tests" ON)
option(PRIMGRASP_BUILD_BENCH "Build the benchmarks" ON)
option(PRIMGRASP_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(PRIMGRASP_FUZZ "Build the fuzz targets with libFuzzer (clang; scripts/fuzz.sh)" OFF)

# Never -march=native: PCL and Eigen built with other SIMD flags crash on alignment.
add_compile_options(-Wall -Wextra -Wpedantic)
if(PRIMGRASP_WERROR)
  add_compile_options(-Werror)
endif()
if(PRIMGRASP_SANITIZE)
  string(REPLACE ";" "," _san "${PRIMGRASP_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
  # GCC 12 with sanitizers warns "may be used uninitialized" inside libstdc++'s <regex>.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  # Eigen stops trusting malloc's 16-byte alignment under AddressSanitizer and then frees with its
  # handmade scheme (the pointer stored before the block), while Debian's PCL libraries, built
  # without sanitizers, allocate points with plain malloc and free them with plain free: a cloud
  # one side allocates and the other frees is a heap overflow. Keep the scheme the binaries use;
  # glibc's and ASan's malloc both return 16-byte-aligned blocks on x86-64.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(PRIMGRASP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PRIMGRASP_FUZZ needs clang (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}: "
                        "run scripts/fuzz.sh, which configures with clang++-14")
  endif()
  # Coverage feedback for libFuzzer in every part of the library a loader may reach.
  add_compile_options(-fsanitize=fuzzer-no-link)
  # Line tables are all a sanitizer or libFuzzer report needs (file:line); full debug information
  # would make the objects three times larger and the build slower.
  add_compile_options(-gline-tables-only)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# Headers of our own come from the top of the tree: #include "model/mesh.h".
set(PRIMGRASP_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
add_compile_definitions(PRIMGRASP_VERSION="${PROJECT_VERSION}")

add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(hand)
add_subdirectory(arm)
add_subdirectory(planning)
add_subdirectory(physics)
add_subdirectory(perception)
add_subdirectory(viz)
add_subdirectory(pipeline)
add_subdirectory(app)
add_subdirectory(tools)

# libprimgrasp.so, the install rules and the CMake package (find_package(primgrasp)).
include(cmake/install.cmake)
if(PRIMGRASP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PRIMGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
# The fuzz targets (libFuzzer with PRIMGRASP_FUZZ; else replayers of their corpus, as tests).
add_subdirectory(fuzz)
if(PRIMGRASP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
