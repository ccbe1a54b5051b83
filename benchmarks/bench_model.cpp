// The reduced model (model/): one full evaluation of Eq. 13 (H, C, D, K, the input wrenches,
// the forward acceleration and the grasp wrenches: coop::forwardDynamics) for N arms, with
// preallocated data. Medians of repetitions and an O(N) complexity fit.
//
// BM_ForwardDynamics uses anisotropic random parameters (full SPD J_o, J_i, damping and
// stiffness): the general path. BM_ForwardDynamicsIsotropic uses isotropic ones (scalar
// multiples of I), like the paper's case (fixtures/paper_peeling.yaml), for which the model
// takes its scalar fast paths.
//
//   build/coop_bench --benchmark_filter=BM_ForwardDynamics
#include <benchmark/benchmark.h>

#include <vector>

#include "coop/model/cooperative.hpp"
#include "random_system.hpp"

namespace {

using namespace coop;
using namespace coop::verification;

constexpr int kStates = 16;  // evaluations cycle through these states (power of two)

void forwardDynamicsBenchmark(benchmark::State& st, bool anisotropic) {
  const int n = static_cast<int>(st.range(0));
  Rng rng(1000 + n);
  const CooperativeModel model = randomModel(rng, n, anisotropic);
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

void BM_ForwardDynamics(benchmark::State& st) {
  forwardDynamicsBenchmark(st, true);
}
void BM_ForwardDynamicsIsotropic(benchmark::State& st) {
  forwardDynamicsBenchmark(st, false);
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

BENCHMARK(BM_ForwardDynamicsIsotropic)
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
