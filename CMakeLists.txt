cmake_minimum_required(VERSION 3.16)
project(coop VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the suite's tolerances and the benchmarks assume an optimized build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(COOP_CCACHE ccache)
if(COOP_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${COOP_CCACHE})
endif()

option(COOP_BUILD_TESTS "Build the Catch2 verification suite" ON)
option(COOP_BUILD_BENCHMARKS "Build the Google Benchmark binary" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_compile_options(-Wall -Wextra)

add_subdirectory(model)
# Layers, bottom up (DESIGN §8): model <- reference <- src (library coop_core + CLI coop)
# <- verification. Nothing below includes anything above it.
foreach(layer reference src)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()

if(COOP_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(verification)  # its suite only with COOP_BUILD_TESTS

if(COOP_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
