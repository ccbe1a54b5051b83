cmake_minimum_required(VERSION 3.16)
project(coop VERSION 0.3.0 LANGUAGES CXX)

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

# Code generation for the build machine's CPU (AVX2/AVX-512, FMA) for coop's own targets: the
# reduced model's evaluation is markedly faster with it (docs/install.md). The binaries then
# need that CPU (CI runs on the same machine kind), and valgrind 3.19 cannot run AVX-512 code:
# configure with -DCOOP_NATIVE=OFF for portable binaries or for valgrind. The flag is not part
# of any target's interface: consumers choose their own -march, and the Eigen layout that would
# depend on it is pinned by coop::model's PUBLIC definitions (model/CMakeLists.txt).
option(COOP_NATIVE "Compile coop's targets with -march=native" ON)
if(COOP_NATIVE)
  add_compile_options(-march=native)
  # GCC 12 warns falsely in its own avx512fintrin.h when Eigen's AVX-512 packets are inlined
  # (GCC bug 105593, fixed in GCC 13): hundreds of lines per build otherwise.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()

# Shared libraries (BUILD_SHARED_LIBS=ON, docs/install.md): every layer becomes a
# libcoop_<layer>.so. -fno-semantic-interposition lets GCC inline and specialize calls between
# the functions of one library in -fPIC code as in a static build (the reduced model's
# evaluation relies on it); nothing interposes coop's symbols.
if(BUILD_SHARED_LIBS AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-semantic-interposition)
endif()

include(GNUInstallDirs)
# Installed executables and shared libraries find coop's shared libraries in <prefix>/lib.
if(NOT DEFINED CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

# The data-dir convention: the build tree has its data where an installed prefix has it,
# <build>/share/coop/fixtures (a link to the source fixtures/; installed: a copy).
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/coop)
if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/coop/fixtures AND NOT IS_SYMLINK ${CMAKE_BINARY_DIR}/share/coop/fixtures)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/fixtures ${CMAKE_BINARY_DIR}/share/coop/fixtures SYMBOLIC)
endif()

# The git revision at configure time (`coop --version`, the verification report's fallback):
# reconfigure to refresh; "unknown" outside a git checkout.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE COOP_CONFIGURE_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE coop_git_result)
if(NOT coop_git_result EQUAL 0 OR COOP_CONFIGURE_GIT_REVISION STREQUAL "")
  set(COOP_CONFIGURE_GIT_REVISION "unknown")
endif()

# The fuzzing build (scripts/fuzz.sh, clang): only the layers the libFuzzer target needs, all
# instrumented for coverage and with ASan + UBSan.
option(COOP_FUZZ "Build only the libFuzzer target fuzz/ (clang)" OFF)
if(COOP_FUZZ)
  add_compile_options(-g -fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  foreach(layer model io fuzz)
    add_subdirectory(${layer})
  endforeach()
  return()
endif()

# Layers, bottom up, one folder and one target each (docs/design.md): model (Eigen only) <-
# control (the controller; Eigen + model) and io (scenario files; yaml-cpp + model) <-
# reference (Simbody) <- sim (plants, closed loop, outputs) <- study (sweeps over scenarios) and
# verification <- app (the `coop` command). Nothing lower includes or links anything higher: the CTest `layers` checks it.
if(COOP_BUILD_TESTS)
  enable_testing()
endif()
foreach(layer model control io reference sim study verification app)
  add_subdirectory(${layer})
endforeach()

# The same rule over the link interfaces, at configure time: a coop target may link only the
# coop targets of the layers below it.
function(coop_check_layer_links target)
  get_target_property(libraries ${target} LINK_LIBRARIES)
  foreach(library IN LISTS libraries)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" library "${library}")
    if(library MATCHES "^coop_" AND NOT library IN_LIST ARGN)
      message(FATAL_ERROR "layering: ${target} links ${library}; it may link only: ${ARGN}")
    endif()
  endforeach()
endfunction()
coop_check_layer_links(coop_model)
coop_check_layer_links(coop_control coop_model)
coop_check_layer_links(coop_io coop_model)
coop_check_layer_links(coop_reference coop_model)
coop_check_layer_links(coop_sim coop_model coop_control coop_io coop_reference)
coop_check_layer_links(coop_study coop_model coop_control coop_io coop_reference coop_sim)
coop_check_layer_links(coop_verification coop_model coop_control coop_io coop_reference coop_sim
                       coop_test_support)
# The Python module, beside app (option COOP_BUILD_PYTHON, on when pybind11 and numpy are
# found).
add_subdirectory(python)
if(COOP_BUILD_TESTS)
  add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DCOOP_SOURCE_DIR=${PROJECT_SOURCE_DIR} -P
                               ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
endif()

include(cmake/install.cmake)
include(cmake/docs.cmake)

if(COOP_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()
