// main() of coop_bench: refuses to time a build without optimization or with assertions, and
// records the build type in the benchmark context (printed with every report).
#include <benchmark/benchmark.h>

#include <cstdio>

#ifndef COOP_BUILD_TYPE
#define COOP_BUILD_TYPE "unknown"
#endif

int main(int argc, char** argv) {
#if !defined(NDEBUG) || !defined(__OPTIMIZE__)
  (void)argc;
  (void)argv;
  std::fprintf(stderr,
               "coop_bench: refusing to run: this is not an optimized build without assertions "
               "(CMAKE_BUILD_TYPE=%s); configure with -DCMAKE_BUILD_TYPE=Release\n",
               COOP_BUILD_TYPE);
  return 1;
#else
  benchmark::AddCustomContext("coop_build_type", COOP_BUILD_TYPE);
  benchmark::AddCustomContext("coop_assertions", "off (NDEBUG)");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
#endif
}
