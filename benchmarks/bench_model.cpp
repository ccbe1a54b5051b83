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
// BM_Textbook* time the textbook transcription (coop/model/textbook.hpp) alone;
// BM_SpeedRatio times fast and textbook interleaved in one run and reports both times and
// their ratio (benchmarks/speed_ratio.hpp; the CTest ratio_guard asserts the same ratio).
//
//   build/coop_bench --benchmark_filter='BM_Forward|BM_Textbook|BM_SpeedRatio'
#include <benchmark/benchmark.h>

#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/model/textbook.hpp"
#include "speed_ratio.hpp"

namespace {

using namespace coop;

using bench::kStates;

template <const SpatialAcceleration& (*evaluate)(const CooperativeModel&, CooperativeData&,
                                                 const ObjectState&, const CooperativeInput&)>
void evaluationBenchmark(benchmark::State& st, bool anisotropic) {
  const int n = static_cast<int>(st.range(0));
  const bench::EvaluationCases cases = bench::makeEvaluationCases(n, anisotropic);
  const CooperativeModel& model = cases.model;
  CooperativeData data(model);
  int k = 0;
  for (auto _ : st) {
    const Vec6& acceleration = evaluate(model, data, cases.states[k], cases.inputs[k]);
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

template <class Evaluate>
void textbookBenchmark(benchmark::State& st, bool anisotropic, const Evaluate& evaluate) {
  const int n = static_cast<int>(st.range(0));
  const bench::EvaluationCases cases = bench::makeEvaluationCases(n, anisotropic);
  int k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(evaluate(cases.model, cases.states[k], cases.inputs[k]));
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
  }
  st.SetComplexityN(n);
  st.counters["arms"] = n;
}

void BM_TextbookForwardAcceleration(benchmark::State& st) {
  textbookBenchmark(st, true, textbook::forwardAcceleration);
}
void BM_TextbookForwardAccelerationIsotropic(benchmark::State& st) {
  textbookBenchmark(st, false, textbook::forwardAcceleration);
}
void BM_TextbookForwardDynamics(benchmark::State& st) {
  textbookBenchmark(st, true, textbook::forwardDynamics);
}

/// Fast and textbook interleaved (speed_ratio.hpp): one iteration of 201 rounds of 64
/// evaluations each; counters fast_ns and textbook_ns (medians per evaluation) and ratio
/// (median of the rounds' textbook / fast).
void speedRatioBenchmark(benchmark::State& st, bench::Evaluation evaluation, bool anisotropic) {
  const int n = static_cast<int>(st.range(0));
  bench::SpeedRatio r;
  for (auto _ : st) r = bench::measureSpeedRatio(evaluation, n, anisotropic, 201, 64);
  st.counters["arms"] = n;
  st.counters["fast_ns"] = r.fast_ns;
  st.counters["textbook_ns"] = r.textbook_ns;
  st.counters["ratio"] = r.ratio;
}
void BM_SpeedRatioForwardAcceleration(benchmark::State& st) {
  speedRatioBenchmark(st, bench::Evaluation::kForwardAcceleration, true);
}
void BM_SpeedRatioForwardAccelerationIsotropic(benchmark::State& st) {
  speedRatioBenchmark(st, bench::Evaluation::kForwardAcceleration, false);
}
void BM_SpeedRatioMatrixFree(benchmark::State& st) {
  speedRatioBenchmark(st, bench::Evaluation::kMatrixFree, true);
}
void BM_SpeedRatioMatrixFreeIsotropic(benchmark::State& st) {
  speedRatioBenchmark(st, bench::Evaluation::kMatrixFree, false);
}
void BM_SpeedRatioForwardDynamics(benchmark::State& st) {
  speedRatioBenchmark(st, bench::Evaluation::kForwardDynamics, true);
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
BENCHMARK(BM_TextbookForwardAcceleration)->Apply(someArmCounts);
BENCHMARK(BM_TextbookForwardAccelerationIsotropic)->Apply(someArmCounts);
BENCHMARK(BM_TextbookForwardDynamics)->Apply(someArmCounts);

void ratioArmCounts(benchmark::internal::Benchmark* b) {
  b->ArgName("N");
  for (int n : {1, 3, 8}) b->Arg(n);
  b->Iterations(1)->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_SpeedRatioForwardAcceleration)->Apply(ratioArmCounts);
BENCHMARK(BM_SpeedRatioForwardAccelerationIsotropic)->Apply(ratioArmCounts);
BENCHMARK(BM_SpeedRatioMatrixFree)->Apply(ratioArmCounts);
BENCHMARK(BM_SpeedRatioMatrixFreeIsotropic)->Apply(ratioArmCounts);
BENCHMARK(BM_SpeedRatioForwardDynamics)->Apply(ratioArmCounts);

}  // namespace
