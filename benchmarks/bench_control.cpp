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
#include "coop/sim/plant.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/sim/simulation.hpp"

namespace {

using namespace coop;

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

/// The controller's inputs at every control step of the first kReplaySteps of the paper's run
/// on the reduced plant (noise off): the plunge and the switch to force control at 2 s.
struct ControlReplay {
  std::vector<double> t;
  std::vector<ObjectState> state;
  std::vector<SpatialForce> h_e_measured;
  std::vector<control::ToolReference> reference;
  std::vector<char> event;
  std::vector<control::AxisSelection> force_axes;
};
constexpr int kReplaySteps = 4096;  // a power of 2

class ReplayRecorder : public sim::ClosedLoopObserver {
 public:
  explicit ReplayRecorder(ControlReplay& replay) : replay_(replay) {}
  void onStep(const sim::StepView& v) override {
    replay_.t.push_back(v.t);
    replay_.state.push_back(*v.state);
    replay_.h_e_measured.push_back(v.h_e_measured);
    replay_.reference.push_back(v.task->reference());
    replay_.event.push_back(v.event ? 1 : 0);
    replay_.force_axes.push_back(v.task->forceAxes());
  }

 private:
  ControlReplay& replay_;
};

const ControlReplay& paperReplay() {
  static const ControlReplay replay = [] {
    const sim::ClosedLoopScenario& s = paperScenario();
    sim::RunOptions options;
    options.noise = false;
    auto plant = sim::makePlant(sim::PlantKind::Reduced, s.model, s.simulation.reduced,
                                s.simulation.reference);
    sim::ClosedLoop loop(s, *plant, options);
    ControlReplay r;
    ReplayRecorder recorder(r);
    loop.addObserver(recorder);
    while (static_cast<int>(r.t.size()) < kReplaySteps && loop.step()) {
    }
    return r;
  }();
  return replay;
}

// One control step on the inputs the closed loop gave it: the recorded measured states, sensed
// wrenches and task references, in order, with the task's axis switches; the controller starts
// again (reset) each time the replay wraps. Its own target then follows the measured object as
// in the loop (max_target_offset_m reports how far it got; a benchmark on random states would
// extrapolate the target without bound).
void BM_ControlStep(benchmark::State& st) {
  const sim::ClosedLoopScenario& s = paperScenario();
  const ControlReplay& r = paperReplay();
  if (static_cast<int>(r.t.size()) != kReplaySteps) {
    st.SkipWithError("the paper's closed loop ended before the replay was recorded");
    return;
  }
  control::CentralizedController controller(s.model, s.controller);
  int k = 0;
  for (auto _ : st) {
    if (k == 0) controller.reset();
    if (r.event[k]) controller.setForceAxes(r.force_axes[k]);
    const control::ControllerOutput& out =
        controller.step(r.t[k], r.state[k], r.h_e_measured[k], r.reference[k]);
    benchmark::DoNotOptimize(out.arm_wrenches_stacked.data());
    benchmark::ClobberMemory();
    k = (k + 1) & (kReplaySteps - 1);
  }
  double max_offset = 0.0;
  controller.reset();
  for (int j = 0; j < kReplaySteps; ++j) {
    if (r.event[j]) controller.setForceAxes(r.force_axes[j]);
    const control::ControllerOutput& out =
        controller.step(r.t[j], r.state[j], r.h_e_measured[j], r.reference[j]);
    max_offset = std::max(max_offset, (out.object_target.pose.p - r.state[j].pose.p).norm());
  }
  st.counters["arms"] = s.model.numArms();
  st.counters["max_target_offset_m"] = max_offset;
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
