// The reduced model (model/): one full model evaluation of Eq. 13 (H, C, D, K, the input
// wrenches and the forward acceleration: coop::forwardAcceleration, what the plant's integrator
// calls) for N arms, with preallocated data. Medians of repetitions and an O(N) complexity fit.
//
// BM_ForwardAcceleration uses anisotropic random parameters (full SPD J_o, J_i, damping and
// stiffness): the general path. BM_ForwardAccelerationIsotropic uses isotropic ones (scalar
// multiples of I), like the paper's case (fixtures/paper_peeling.yaml), for which the model
// takes its scalar fast paths. BM_ForwardAccelerationMatrixFree is the same acceleration
// without forming H, C, D, K (what the reduced plant calls); BM_ForwardDynamics adds what the
// acceleration does not need: the arms' motions (Eq. 8-10), F_i (Eq. 7) and the grasp
// wrenches (Eq. 38).
//
//   build/coop_bench --benchmark_filter=BM_Forward
#include <benchmark/benchmark.h>

#include <vector>

#include "coop/model/cooperative.hpp"
#include "random_system.hpp"

namespace {

using namespace coop;
using namespace coop::verification;

constexpr int kStates = 16;  // evaluations cycle through these states (power of two)

template <const Vec6& (*evaluate)(const CooperativeModel&, CooperativeData&, const ObjectState&,
                                  const CooperativeInput&)>
void evaluationBenchmark(benchmark::State& st, bool anisotropic) {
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
    const Vec6& acceleration = evaluate(model, data, states[k], inputs[k]);
    benchmark::DoNotOptimize(acceleration.data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
  st.SetComplexityN(n);
  st.counters["arms"] = n;
}

void BM_ForwardAcceleration(benchmark::State& st) {
  evaluationBenchmark<forwardAcceleration>(st, true);
}
void BM_ForwardAccelerationIsotropic(benchmark::State& st) {
  evaluationBenchmark<forwardAcceleration>(st, false);
}
void BM_ForwardAccelerationMatrixFree(benchmark::State& st) {
  evaluationBenchmark<forwardAccelerationMatrixFree>(st, true);
}
void BM_ForwardAccelerationMatrixFreeIsotropic(benchmark::State& st) {
  evaluationBenchmark<forwardAccelerationMatrixFree>(st, false);
}
void BM_ForwardDynamics(benchmark::State& st) {
  evaluationBenchmark<forwardDynamics>(st, true);
}
void BM_ForwardDynamicsIsotropic(benchmark::State& st) {
  evaluationBenchmark<forwardDynamics>(st, false);
}

void allArmCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("N");
  for (int n : {1, 2, 3, 4, 8, 16, 64}) b->Arg(n);
  b->Repetitions(15)->ReportAggregatesOnly(true)->Complexity(benchmark::oN);
}
void someArmCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("N");
  for (int n : {3, 8}) b->Arg(n);
  b->Repetitions(15)->ReportAggregatesOnly(true);
}

BENCHMARK(BM_ForwardAcceleration)->Apply(allArmCounts);
BENCHMARK(BM_ForwardAccelerationIsotropic)->Apply(allArmCounts);
BENCHMARK(BM_ForwardAccelerationMatrixFree)->Apply(someArmCounts);
BENCHMARK(BM_ForwardAccelerationMatrixFreeIsotropic)->Apply(someArmCounts);
BENCHMARK(BM_ForwardDynamics)->Apply(someArmCounts);
BENCHMARK(BM_ForwardDynamicsIsotropic)->Apply(someArmCounts);

}  // namespace
