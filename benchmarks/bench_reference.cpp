// The Simbody reference (reference/) beside the reduced model, for the paper's three-arm case:
//  - one forward-dynamics evaluation (place the bodies, project, realize accelerations, read
//    the weld reactions) against one coop::forwardDynamics;
//  - one simulated second (RK-Merson with projection every step), either in one advanceTo
//    call or at a 1 kHz control rate (1000 advanceTo calls with zero-order-held inputs),
//    against the same second of the reduced model with classical RK4 at 1 ms.
// Each reports `ratio_to_reduced` = reference CPU time / reduced CPU time (the reduced model
// timed in the same run, median of batches). Medians of repetitions.
//
//   build/coop_bench --benchmark_filter=Reference
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/reference/reference_model.hpp"
#include "coop/reference/reference_simulator.hpp"
#include "random_system.hpp"
#include "reference_reduced_integrator.hpp"
#include "reference_systems.hpp"

namespace {

using namespace coop;
using namespace coop::verification;

/// CPU time of this thread [s]: the ratios compare CPU times, so they hold on a loaded machine.
double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr int kStates = 16;  // evaluations cycle through these states (power of two)

/// Paper-like states near the paper's start, with random inputs.
void paperStates(std::vector<ObjectState>& states, std::vector<CooperativeInput>& inputs) {
  Rng rng(33);
  for (int k = 0; k < kStates; ++k) {
    ObjectState x = paperStartState();
    x.pose.p += randomVec3(rng, 0.2);
    x.pose.q = Quat(Eigen::AngleAxisd(0.2, randomVec3(rng, 1.0).normalized()));
    x.twist = randomVec6(rng, 0.3);
    states.push_back(x);
    inputs.push_back(randomInput(rng, x, 3));
  }
}

/// Median over batches of the seconds one call of f takes.
template <class F>
double medianSeconds(F&& f, int batches, int calls_per_batch) {
  std::vector<double> t(batches);
  for (int b = 0; b < batches; ++b) {
    const double start = cpuSeconds();
    for (int c = 0; c < calls_per_batch; ++c) f();
    t[b] = (cpuSeconds() - start) / calls_per_batch;
  }
  std::nth_element(t.begin(), t.begin() + batches / 2, t.end());
  return t[batches / 2];
}

void BM_ReferenceForwardDynamics(benchmark::State& st) {
  const CooperativeModel model = paperModel();
  std::vector<ObjectState> states;
  std::vector<CooperativeInput> inputs;
  paperStates(states, inputs);
  ReferenceModel reference(model);
  ReferenceEvaluation out;
  CooperativeData data(model);
  int k = 0;
  const double start = cpuSeconds();
  for (auto _ : st) {
    reference.evaluate(states[k], inputs[k], out);
    benchmark::DoNotOptimize(out.acceleration.data());
    k = (k + 1) & (kStates - 1);
  }
  const double reference_s = (cpuSeconds() - start) / static_cast<double>(st.iterations());
  int j = 0;
  const double reduced_s = medianSeconds(
      [&] {
        const Vec6& a = forwardDynamics(model, data, states[j], inputs[j]);
        benchmark::DoNotOptimize(a.data());
        j = (j + 1) & (kStates - 1);
      },
      15, 2000);
  st.counters["reduced_ns"] = 1e9 * reduced_s;
  st.counters["ratio_to_reduced"] = reference_s / reduced_s;
  st.counters["arms"] = 3;
}

/// Smooth inputs for the simulated second: desired object pose oscillating about the start,
/// arm wrenches carrying the weight.
InputFunction smoothPaperInputs(const CooperativeModel& model) {
  const ObjectState x0 = paperStartState();
  const Vec6 weight_share =
      (Vec6() << -model.object.mass * model.gravity / model.numArms(), Vec3::Zero()).finished();
  return [x0, weight_share](double t, const ObjectState&, CooperativeInput& in) {
    in.desired.pose.p = x0.pose.p + Vec3(0.2 * std::sin(t), 0.1 * std::cos(2 * t), 0.0);
    in.desired.twist.head<3>() = Vec3(0.2 * std::cos(t), -0.2 * std::sin(2 * t), 0.0);
    in.desired.acceleration.head<3>() = Vec3(-0.2 * std::sin(t), -0.4 * std::cos(2 * t), 0.0);
    for (Vec6& h : in.arm_wrenches) h = weight_share;
  };
}

/// range(0): number of advanceTo calls per simulated second (1: free stepping; 1000: a 1 kHz
/// controller with zero-order-held outputs).
void BM_ReferenceSimulatedSecond(benchmark::State& st) {
  const CooperativeModel model = paperModel();
  const long calls = st.range(0);
  const InputFunction inputs = smoothPaperInputs(model);
  ReferenceIntegratorOptions options;  // defaults: accuracy 1e-9, constraint tolerance 1e-10
  long steps = 0;
  const double start = cpuSeconds();
  for (auto _ : st) {
    ReferenceSimulator sim(model, options);
    sim.setInputFunction(inputs);
    sim.initialize(0.0, paperStartState());
    for (long c = 1; c <= calls; ++c) sim.advanceTo(static_cast<double>(c) / calls);
    steps += sim.getStatistics().steps_taken;
    benchmark::DoNotOptimize(sim.getObjectState().pose.p.data());
  }
  const double reference_s = (cpuSeconds() - start) / static_cast<double>(st.iterations());
  const double reduced_s = medianSeconds(
      [&] {
        ReducedRk4 reduced(model, inputs, 1e-3);
        reduced.initialize(0.0, paperStartState());
        for (long c = 1; c <= calls; ++c) reduced.advanceTo(static_cast<double>(c) / calls);
        benchmark::DoNotOptimize(reduced.state().pose.p.data());
      },
      5, 1);
  st.counters["reference_steps"] = static_cast<double>(steps) / st.iterations();
  st.counters["reduced_rk4_1ms_ms"] = 1e3 * reduced_s;
  st.counters["ratio_to_reduced"] = reference_s / reduced_s;
}

BENCHMARK(BM_ReferenceForwardDynamics)
    ->Name("BM_ReferenceForwardDynamics/N:3")
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(15)
    ->ReportAggregatesOnly(true);

BENCHMARK(BM_ReferenceSimulatedSecond)
    ->Name("BM_ReferenceSimulatedSecond/N:3")
    ->ArgName("calls")
    ->Arg(1)
    ->Arg(1000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
