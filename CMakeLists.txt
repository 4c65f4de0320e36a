cmake_minimum_required(VERSION 3.25)
# C is enabled because PCL's VTK (later modules) brings MPI C targets.
project(gprmap VERSION 0.1.0 DESCRIPTION "GPR underground mapping and localization" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GPRMAP_BUILD_TESTS "Build the tests" ON)
option(GPRMAP_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(GPRMAP_NATIVE "Optimize for the building machine's CPU (-march=native)" ON)
option(GPRMAP_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(GPRMAP_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GPRMAP_BUILD_FUZZERS needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(gprmap_helpers)
include(dep_threads)
include(dep_eigen)
include(dep_json)
include(dep_logging)
include(dep_cli11)
include(dep_hdf5)
include(dep_opencv)
include(dep_fftw)
include(dep_torch)

# Where the shared reference data (gprMax outputs, real GPR files) lives: beside the checkout.
set(GPRMAP_REFERENCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/reference"
    CACHE PATH "Folder with the shared reference data")

add_subdirectory(src)
add_subdirectory(tools/gprmap)

if(GPRMAP_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

if(GPRMAP_BUILD_TESTS)
  include(dep_gtest)
  enable_testing()
  add_subdirectory(tests)
endif()
