// The reduced model (model/): one full evaluation of Eq. 13 (H, C, D, K, the input wrenches,
// the forward acceleration and the grasp wrenches: coop::forwardDynamics) for N arms, with
// preallocated data. Medians of repetitions and an O(N) complexity fit.
//
//   build/coop_bench --benchmark_filter=ForwardDynamics
#include <benchmark/benchmark.h>

#include <vector>

#include "coop/model/cooperative.hpp"
#include "random_system.hpp"

namespace {

using namespace coop;
using namespace coop::verification;

constexpr int kStates = 16;  // evaluations cycle through these states (power of two)

void BM_ForwardDynamics(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  Rng rng(1000 + n);
  const CooperativeModel model = randomModel(rng, n, /*anisotropic=*/true);
  CooperativeData data(model);
  std::vector<ObjectState> states;
  std::vector<CooperativeInput> inputs;
  for (int k = 0; k < kStates; ++k) {
    states.push_back(randomState(rng));
    inputs.push_back(randomInput(rng, states.back(), n));
  }
  int k = 0;
  for (auto _ : st) {
    const Vec6& acceleration = forwardDynamics(model, data, states[k], inputs[k]);
    benchmark::DoNotOptimize(acceleration.data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
  st.SetComplexityN(n);
  st.counters["arms"] = n;
}

BENCHMARK(BM_ForwardDynamics)
    ->ArgName("N")
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(64)
    ->Repetitions(15)
    ->ReportAggregatesOnly(true)
    ->Complexity(benchmark::oN);

}  // namespace
