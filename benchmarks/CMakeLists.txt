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

add_executable(coop_bench ${coop_bench_sources})
if(TARGET coop_test_support)
  list(APPEND coop_bench_libs coop_test_support)
else()  # tests not configured: build the random-system helpers into the benchmark itself
  target_sources(coop_bench PRIVATE ${PROJECT_SOURCE_DIR}/verification/support/random_system.cpp)
  target_include_directories(coop_bench PRIVATE ${PROJECT_SOURCE_DIR}/verification/support)
endif()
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
