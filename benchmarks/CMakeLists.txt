# coop_bench: one Google Benchmark binary from benchmarks/bench_*.cpp. bench_main.cpp holds
# main(), which refuses a build with assertions (no NDEBUG) and records the build type in the
# benchmark context. Files that need a layer are globbed in only when that layer's target
# exists: bench_reference.cpp needs coop_reference, bench_control.cpp needs coop_sim.
find_package(benchmark REQUIRED)

file(GLOB coop_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
set(coop_bench_libs benchmark::benchmark coop_model)
if(TARGET coop_reference)
  list(APPEND coop_bench_libs coop_reference)
else()
  list(FILTER coop_bench_sources EXCLUDE REGEX "/bench_reference\\.cpp$")
endif()
if(TARGET coop_sim)
  list(APPEND coop_bench_libs coop_sim)
else()
  list(FILTER coop_bench_sources EXCLUDE REGEX "/bench_control\\.cpp$")
endif()

# The random systems of verification/support: its library, or (tests not configured) its source
# built into the target itself.
function(coop_use_random_systems target)
  if(TARGET coop_test_support)
    target_link_libraries(${target} PRIVATE coop_test_support)
  else()
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/verification/support/random_system.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/verification/support)
  endif()
endfunction()

add_executable(coop_bench ${coop_bench_sources})
coop_use_random_systems(coop_bench)
target_link_libraries(coop_bench PRIVATE ${coop_bench_libs})

set(coop_bench_build_type "${CMAKE_BUILD_TYPE}")
if(NOT coop_bench_build_type)
  set(coop_bench_build_type "none")
endif()
target_compile_definitions(coop_bench PRIVATE COOP_BUILD_TYPE="${coop_bench_build_type}")
if(coop_bench_build_type STREQUAL "Debug")
  message(WARNING "coop_bench in a Debug build: it will refuse to run (configure Release).")
endif()
# A predictable place: <build>/coop_bench.
set_target_properties(coop_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The speed guard (benchmarks/ratio_guard.cpp): the fast model at least 2.5x its textbook
# transcription, timed interleaved in one process. A CTest, run serially (a parallel test on the
# same core would only add noise).
add_executable(ratio_guard ratio_guard.cpp)
target_link_libraries(ratio_guard PRIVATE coop_model)
coop_use_random_systems(ratio_guard)
if(COOP_BUILD_TESTS)
  add_test(NAME ratio_guard COMMAND ratio_guard)
  set_tests_properties(ratio_guard PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE SKIP_RETURN_CODE 77)
endif()
