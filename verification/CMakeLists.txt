# verification/: the independent checks (support/: random systems, the Newton-Euler solver),
# the library behind `coop verify` (lib/), and the Catch2 suite (test_*.cpp) that asserts the
# same checks. The libraries are always built (the CLI's `verify` needs them); the suite only
# with COOP_BUILD_TESTS.

add_library(coop_test_support STATIC support/random_system.cpp support/newton_euler.cpp
                                     support/finite_differences.cpp)
target_include_directories(coop_test_support PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/support>)
target_link_libraries(coop_test_support PUBLIC coop_model)
# Linked into coop_verification, which may be a shared library (BUILD_SHARED_LIBS).
set_target_properties(coop_test_support PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME test_support)

# coop_verification (coop::verification): the check framework, the report writers and the checks
# behind `coop verify` and `coop golden` (verification/lib). The Catch2 suite verify_tests
# asserts the same check functions the report runs.
if(TRUE)
  file(GLOB coop_verification_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/src/*.cpp)
  add_library(coop_verification ${coop_verification_sources})
  add_library(coop::verification ALIAS coop_verification)
  set_target_properties(coop_verification PROPERTIES EXPORT_NAME verification)
  target_include_directories(coop_verification
                             PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/lib/include>
                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # The support code is an implementation detail: none of the public headers include it.
  target_link_libraries(coop_verification PUBLIC coop_sim coop_reference PRIVATE coop_test_support)
  target_compile_definitions(
    coop_verification PRIVATE COOP_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
                              COOP_GIT_REVISION="${COOP_CONFIGURE_GIT_REVISION}")
endif()

if(NOT COOP_BUILD_TESTS)
  return()
endif()

# The Catch2 suites registered with CTest, one per layer. Test sources are picked up by prefix:
# test_model_*.cpp, test_reference_*.cpp, test_io_*.cpp, test_control_*.cpp, test_verify_*.cpp.
find_package(Catch2 REQUIRED)
include(Catch)

add_library(coop_catch_main STATIC catch_main.cpp)
target_link_libraries(coop_catch_main PUBLIC Catch2::Catch2)

# coop_add_test_suite(NAME PREFIX LIBS...): one executable from all PREFIX*.cpp files.
function(coop_add_test_suite name prefix)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${prefix}*.cpp)
  if(sources)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE coop_catch_main coop_test_support ${ARGN})
    catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
  endif()
endfunction()

coop_add_test_suite(model_tests test_model_ coop_model)
# The allocation guard replaces malloc and the global operator new, so it is its own executable.
add_executable(model_alloc_tests alloc/test_model_alloc.cpp alloc/allocation_counter.cpp)
target_link_libraries(model_alloc_tests PRIVATE coop_catch_main coop_test_support coop_model)
catch_discover_tests(model_alloc_tests TEST_PREFIX "model_alloc_tests:" PROPERTIES TIMEOUT 600)
if(TARGET coop_reference)
  coop_add_test_suite(reference_tests test_reference_ coop_reference)
endif()
if(TARGET coop_sim)
  coop_add_test_suite(io_tests test_io_ coop_io)
  coop_add_test_suite(control_tests test_control_ coop_sim)
  # The controller's allocation guard interposes the allocators: its own executable.
  add_executable(control_alloc_tests alloc/test_control_alloc.cpp alloc/allocation_counter.cpp)
  target_link_libraries(control_alloc_tests PRIVATE coop_catch_main coop_test_support coop_sim)
  catch_discover_tests(control_alloc_tests TEST_PREFIX "control_alloc_tests:" PROPERTIES TIMEOUT 600)
  coop_add_test_suite(verify_tests test_verify_ coop_sim)
endif()
# io_tests run the `coop` binary and read the fixtures.
if(TARGET io_tests)
  target_compile_definitions(io_tests PRIVATE COOP_BINARY="$<TARGET_FILE:coop>"
                                              COOP_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
  add_dependencies(io_tests coop)
endif()
if(TARGET verify_tests AND TARGET coop_verification)
  target_link_libraries(verify_tests PRIVATE coop_verification)
endif()
# The printed-equation adjudications live in coop_verification (coop verify runs them too).
if(TARGET reference_tests AND TARGET coop_verification)
  target_link_libraries(reference_tests PRIVATE coop_verification)
endif()
if(TARGET coop_verification)  # the `coop` target (app/) is defined after this folder
  # `coop verify --quick` is part of CTest.
  # The printed-equation records the reference suites write (to their working directory, this
  # build directory, unless COOP_RESULTS_DIR is set) fill the report's table when present.
  add_test(NAME verify_quick COMMAND coop verify --quick --out ${CMAKE_BINARY_DIR}/verify-quick
                                     --results ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(verify_quick PROPERTIES TIMEOUT 300)
  # `coop verify --quick SCENARIO` on a user's 2-arm system: every applicable check passes.
  add_test(NAME verify_user_quick
           COMMAND coop verify --quick ${CMAKE_BINARY_DIR}/share/coop/fixtures/verify/two_arms.yaml
                   --out ${CMAKE_BINARY_DIR}/verify-user-quick
                   --junit ${CMAKE_BINARY_DIR}/verify-user-quick/junit.xml)
  set_tests_properties(verify_user_quick PROPERTIES TIMEOUT 300)
  # The golden regression: the built-in golden set (fixtures/golden of the build tree's data
  # directory) re-simulated, every case in full (about 20 s); exit 1 on a difference above
  # tolerance.
  add_test(NAME golden_compare COMMAND coop golden check
                                       ${CMAKE_BINARY_DIR}/share/coop/fixtures/golden)
  set_tests_properties(golden_compare PROPERTIES TIMEOUT 300)
endif()
# Progress lines of simulate, golden and sweep: on a terminal, with --quiet, on a pipe.
if(TARGET coop_study)
  add_test(NAME progress_cli COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/progress_test.sh
                                     $<TARGET_FILE:coop>)
  set_tests_properties(progress_cli PROPERTIES TIMEOUT 120)
endif()
# The study layer's suite (sweep files, run directories, collect, Slurm scripts).
if(TARGET coop_study)
  coop_add_test_suite(study_tests test_study_ coop_study)
  target_compile_definitions(study_tests PRIVATE COOP_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
endif()
# `coop sweep` on the command line (bad input, GNU parallel shards) and on a real single-node
# Slurm (started and stopped by the script; skipped unless root).
if(TARGET coop_study)
  add_test(NAME sweep_cli COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/sweep_cli_test.sh
                                  $<TARGET_FILE:coop>)
  add_test(NAME sweep_slurm COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/slurm_test.sh
                                    $<TARGET_FILE:coop>)
  set_tests_properties(sweep_cli sweep_slurm PROPERTIES TIMEOUT 300)
  set_tests_properties(sweep_slurm PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
