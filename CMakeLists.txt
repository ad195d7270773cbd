cmake_minimum_required(VERSION 3.25)
project(archimedes VERSION 0.1.0 LANGUAGES CXX C
        DESCRIPTION "Exact assembly-sequence planner for mechanical CAD models")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ARCHIMEDES_WERROR "Treat compiler warnings as errors" OFF)
option(ARCHIMEDES_BUILD_TESTS "Build the test suite" ON)
option(ARCHIMEDES_NATIVE "Compile with -march=native (not portable)" OFF)
# x86-64-v2 (2009 on: POPCNT, SSE4.2): part sets count their bits with one instruction, not
# libgcc's software popcount.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  option(ARCHIMEDES_X86_64_V2 "Compile for the x86-64-v2 baseline (POPCNT, SSE4.2)" ON)
endif()
option(ARCHIMEDES_BUILD_BENCHMARKS "Build the benchmark executables (need FCL)" ON)
option(ARCHIMEDES_FUZZ "Instrument every target for libFuzzer and AddressSanitizer and build the readers' fuzz targets (clang)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(ArchimedesTargetDefaults)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(OpenCASCADE REQUIRED COMPONENTS FoundationClasses ModelingData
             ModelingAlgorithms Visualization ApplicationFramework DataExchange)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)

add_subdirectory(kernels)
add_subdirectory(src)
add_subdirectory(datasets)
add_subdirectory(reports)
add_subdirectory(pipelines)
if(ARCHIMEDES_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(ARCHIMEDES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARCHIMEDES_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
