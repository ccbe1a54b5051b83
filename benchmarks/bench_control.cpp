// The controller (control/): one control step for N = 3 (HIC Eq. 4 + frames Eq. 25-26 +
// inverse dynamics Eq. 22 + distribution Eq. 23 + coordination Eq. 24; goal <= 1 us median, no
// heap allocation), and the wall time of the paper's 200 s scenario (noise off) on each plant
// with the real-time factor (goals: reduced >= 1000x real time, >= 100x faster than the
// reference). Medians and minima of repetitions; the scenario prints each repetition.
//
//   build/coop_bench --benchmark_filter=Control
//   build/coop_bench --benchmark_filter=Scenario     (the reference takes minutes)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <string>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "random_system.hpp"

namespace {

using namespace coop;
using namespace coop::verification;

constexpr int kStates = 16;

/// The fastest repetition, reported next to Google Benchmark's mean and median: on a shared
/// host other load only ever adds time, so the minimum is the least disturbed measurement
/// (the median is the typical one). Google Benchmark applies a statistic to the counters too,
/// so BM_Scenario, whose real-time factor would then be the slowest repetition's, prints its
/// repetitions instead.
double minimum(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

std::string sourceRoot() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/benchmarks/"));
}

const sim::ClosedLoopScenario& paperScenario() {
  static const sim::ClosedLoopScenario s =
      sim::loadClosedLoopScenario(sourceRoot() + "/fixtures/paper_peeling.yaml");
  return s;
}

void BM_ControlStep(benchmark::State& st) {
  const sim::ClosedLoopScenario& s = paperScenario();
  Rng rng(31);
  control::CentralizedController controller(s.model, s.controller);
  std::vector<ObjectState> states;
  std::vector<Vec6> wrenches;
  for (int k = 0; k < kStates; ++k) {
    ObjectState x = s.simulation.initial_state;
    x.pose.p += randomVec3(rng, 0.01);
    x.twist = randomVec6(rng, 0.1);
    states.push_back(x);
    wrenches.push_back(randomVec6(rng, 20.0));
  }
  control::ToolReference reference;
  reference.pose.p.y() = s.task.depth;
  reference.wrench[0] = -s.task.force;
  int k = 0;
  double t = 0.0;
  for (auto _ : st) {
    const control::ControllerOutput& out = controller.step(t, states[k], wrenches[k], reference);
    benchmark::DoNotOptimize(out.arm_wrenches_stacked.data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kStates - 1);
    t += controller.period();
  }
  st.counters["arms"] = s.model.numArms();
}
BENCHMARK(BM_ControlStep)
    ->Repetitions(15)
    ->ComputeStatistics("min", minimum)
    ->ReportAggregatesOnly(true);

void BM_Scenario(benchmark::State& st) {
  const sim::ClosedLoopScenario& s = paperScenario();
  const auto kind = static_cast<sim::PlantKind>(st.range(0));
  sim::RunOptions options;
  options.noise = false;
  double simulated = 0.0, wall = 0.0;
  // The page faults of the repetition (mostly the first touch of the recording: a process's
  // first repetitions pay them, docs/performance.md "The recording").
  const auto minorFaults = [] {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_minflt);
  };
  const double faults_before = minorFaults();
  for (auto _ : st) {
    auto plant = sim::makePlant(kind, s.model, s.simulation.reduced, s.simulation.reference);
    const sim::RunResult r = sim::runClosedLoop(s, *plant, options);
    if (!r.complete) {
      st.SkipWithError(r.failure.c_str());
      return;
    }
    simulated = r.end_time - s.simulation.start_time;
    wall = r.wall_seconds;
  }
  st.counters["page_faults"] = minorFaults() - faults_before;
  st.counters["simulated_s"] = simulated;
  st.counters["real_time_factor"] = wall > 0.0 ? simulated / wall : 0.0;
  st.SetLabel(sim::plantName(kind));
}
BENCHMARK(BM_Scenario)
    ->ArgName("plant")
    ->Arg(static_cast<int>(sim::PlantKind::Reduced))
    ->Iterations(1)
    ->Repetitions(9)
    ->Unit(benchmark::kSecond);  // every repetition shown, with its own real-time factor
BENCHMARK(BM_Scenario)
    ->ArgName("plant")
    ->Arg(static_cast<int>(sim::PlantKind::Reference))
    ->Iterations(1)
    ->Repetitions(1)
    ->Unit(benchmark::kSecond);

}  // namespace
