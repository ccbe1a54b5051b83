// The closed loop on the paper's scenario (fixtures/paper_peeling.yaml): the acceptance
// claims of design §7 on the first 30 s of the reduced plant (noise off), the reduced and the
// reference plants against each other over a few seconds, determinism with noise, and the
// plunge against the closed-form critically damped response.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "coop/control/environment.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/sim/step_adjuster.hpp"

using namespace coop;
using namespace coop::sim;

namespace {

/// The repository root from this file's path (CMake compiles it by absolute path).
std::string sourceRoot() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/verification/"));
}

const ClosedLoopScenario& paperScenario() {
  static const ClosedLoopScenario s =
      loadClosedLoopScenario(sourceRoot() + "/fixtures/paper_peeling.yaml");
  return s;
}

struct Recorded {
  RunResult result;
  std::vector<TrajectorySample> steps;
};

Recorded run(PlantKind kind, double duration, bool noise, std::uint64_t seed = 1,
             const ReducedPlantOptions* reduced = nullptr,
             const ReferencePlantOptions* reference = nullptr) {
  const ClosedLoopScenario& s = paperScenario();
  auto plant = makePlant(kind, s.model, reduced ? *reduced : s.simulation.reduced,
                         reference ? *reference : s.simulation.reference);
  Recorded r;
  RunOptions o;
  o.duration = duration;
  o.noise = noise;
  o.seed = seed;
  o.on_step = [&r](const TrajectorySample& row) { r.steps.push_back(row); };
  r.result = runClosedLoop(s, *plant, o);
  return r;
}

/// The largest differences between two runs of the same steps: tool position [m], h_e [N] and
/// every arm's grasp wrench h_i on the output rows [N].
struct RunDifference {
  double tool_position = 0.0, tool_wrench = 0.0, grasp_wrench = 0.0;
};
RunDifference maxDifference(const Recorded& a, const Recorded& b) {
  REQUIRE(a.steps.size() == b.steps.size());
  REQUIRE(a.result.samples.size() == b.result.samples.size());
  RunDifference d;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    d.tool_position =
        std::max(d.tool_position,
                 (a.steps[k].tool_position - b.steps[k].tool_position).cwiseAbs().maxCoeff());
    d.tool_wrench = std::max(
        d.tool_wrench, (a.steps[k].tool_wrench - b.steps[k].tool_wrench).cwiseAbs().maxCoeff());
  }
  for (std::size_t row = 0; row < a.result.samples.size(); ++row)
    for (int i = 0; i < a.result.num_arms; ++i)
      d.grasp_wrench = std::max(
          d.grasp_wrench,
          (a.result.arm(row, i).wrench - b.result.arm(row, i).wrench).cwiseAbs().maxCoeff());
  return d;
}

}  // namespace

TEST_CASE("Closed loop, reduced plant, 30 s, noise off: design §7 claims", "[control][sim]") {
  const Recorded r = run(PlantKind::Reduced, 30.0, false);
  REQUIRE(r.result.complete);
  const RunMetrics& m = r.result.metrics;
  const ClosedLoopScenario& s = paperScenario();
  // Fig. 7-8: Y in the 2 % band within 1.5 s, overshoot <= 0.5 %.
  CHECK(m.y_settling_time >= 0.0);
  CHECK(m.y_settling_time <= s.acceptance.settling_time);
  CHECK(m.y_overshoot <= s.acceptance.overshoot);
  // Fig. 9-12: from 1 s after each switch, |h_e - h_t^d| < 2 % of |F| on X and Z.
  REQUIRE(m.legs.size() >= 4);  // plunge, -X, -Z, +X (cut at 30 s)
  for (const LegMetrics& leg : m.legs) {
    INFO("leg " << leg.index << " " << leg.phase << " from " << leg.start << " s");
    CHECK(leg.samples > 0);
    CHECK(leg.max_error_x < s.acceptance.force_tolerance * s.task.force);
    CHECK(leg.max_error_z < s.acceptance.force_tolerance * s.task.force);
  }
  // Fig. 13-14: -X to x_min, then a 0.2 m step down, then back along +X.
  CHECK(m.legs[1].phase == "-x");
  CHECK(m.legs[2].phase == "-z");
  CHECK(m.legs[3].phase == "+x");
  CHECK(m.x_min == Approx(s.task.x_min).margin(s.acceptance.path_tolerance));
  CHECK(m.legs[1].z_mean - m.legs[3].z_mean ==
        Approx(s.task.z_step).margin(s.acceptance.path_tolerance));
  // Steady tool speed F / (A_f d_m) = 0.1 m/s on the -X leg: 2 m in about 20 s.
  CHECK(m.legs[1].end - m.legs[1].start == Approx(2.0 / 0.1).epsilon(0.01));
  // The commanded wrenches carry no internal wrench (Eq. 23).
  CHECK(m.max_internal_commanded < 1e-9);
}

TEST_CASE("Closed loop: the plunge is the critically damped HIC response", "[control][sim]") {
  // y(t) = y0 + d (1 - (1 + w t) e^{-w t}), w = sqrt(K/M) = 4: the perfect-model loop follows
  // Eq. 4 up to the zero-order hold (1 ms).
  const Recorded r = run(PlantKind::Reduced, 2.0, false);
  REQUIRE(r.result.complete);
  double worst = 0.0;
  for (const TrajectorySample& row : r.steps) {
    const double t = row.t;
    const double y = 2.0 + 0.01 * (1.0 - (1.0 + 4.0 * t) * std::exp(-4.0 * t));
    worst = std::max(worst, std::abs(row.tool_position.y() - y));
  }
  INFO("max |y - y_closed_form| = " << worst << " m");
  CHECK(worst < 2e-5);  // 0.2 % of the 1 cm step
  // It is not vacuous: an other damping would differ by far more.
  double other = 0.0;
  for (const TrajectorySample& row : r.steps) {
    const double t = row.t;
    const double y_underdamped =
        2.0 +
        0.01 * (1.0 - std::exp(-2.0 * t) * (std::cos(std::sqrt(12.0) * t) +
                                            2.0 / std::sqrt(12.0) * std::sin(std::sqrt(12.0) * t)));
    other = std::max(other, std::abs(row.tool_position.y() - y_underdamped));
  }
  CHECK(other > 1e-3);
}

TEST_CASE("Closed loop: reduced and reference plants agree over 3 s", "[control][sim][reference]") {
  const Recorded a = run(PlantKind::Reduced, 3.0, false);
  const Recorded b = run(PlantKind::Reference, 3.0, false);
  REQUIRE(a.result.complete);
  REQUIRE(b.result.complete);
  // The plants' grasp wrenches h_i on every output row, the first (t0, right after the
  // controller's first step) included: both see the inputs held at that moment.
  const RunDifference d = maxDifference(a, b);
  INFO("max tool position difference " << d.tool_position << " m, max h_e difference "
                                       << d.tool_wrench << " N, max h_i difference "
                                       << d.grasp_wrench << " N");
  CHECK(d.tool_position < 1e-6);
  CHECK(d.tool_wrench < 1e-4);
  CHECK(d.grasp_wrench < 1e-4);
  CHECK(std::abs(a.result.samples[0].internal_measured - b.result.samples[0].internal_measured) <
        1e-6);
  // The raster started (a force leg is in the comparison), and the welds held.
  CHECK(a.steps.back().tool_position.x() < -0.05);
  CHECK(b.result.metrics.max_constraint_error < 1e-9);

  // With noise: the held sensor noise and object disturbance reach both plants alike.
  const Recorded an = run(PlantKind::Reduced, 1.0, true, 3);
  const Recorded bn = run(PlantKind::Reference, 1.0, true, 3);
  const double dpn = maxDifference(an, bn).tool_position;
  INFO("with noise: max tool position difference " << dpn << " m");
  CHECK(dpn < 1e-6);
  CHECK((an.steps.back().tool_position - a.steps[1000].tool_position).norm() > 1e-4);
}

TEST_CASE("Closed loop, reference plant: grasp_joints mobilizers and constraints agree over 1 s",
          "[control][sim][reference][grasp_joints]") {
  // The paper's loop (noise off) on the reference plant with every arm welded by a
  // Constraint::Weld, and with arms 2 and 3 Weld-mobilized (the fixture's setting).
  ReferencePlantOptions constraints = paperScenario().simulation.reference;
  ReferencePlantOptions mobilizers = constraints;
  constraints.grasp_joints = ReferenceGraspJoints::Constraints;
  mobilizers.grasp_joints = ReferenceGraspJoints::Mobilizers;
  const Recorded a = run(PlantKind::Reference, 1.0, false, 1, nullptr, &constraints);
  const Recorded b = run(PlantKind::Reference, 1.0, false, 1, nullptr, &mobilizers);
  REQUIRE(a.result.complete);
  REQUIRE(b.result.complete);
  const RunDifference d = maxDifference(a, b);
  WARN("grasp_joints, 1 s: max tool position difference "
       << d.tool_position << " m, max h_e difference " << d.tool_wrench << " N, max h_i difference "
       << d.grasp_wrench << " N");
  // Measured 2026-12-17: 2.7e-15 m, 1.5e-13 N, 1.4e-12 N (rounding: both take the same
  // steps); the tolerances leave about 1000x.
  CHECK(d.tool_position < 1e-12);
  CHECK(d.tool_wrench < 1e-10);
  CHECK(d.grasp_wrench < 1e-9);
  // Arm 1's weld is still a constraint and still held.
  CHECK(b.result.metrics.max_constraint_error < 1e-9);
  CHECK(b.result.metrics.max_constraint_error > 0.0);
}

TEST_CASE("Reduced plant: every stepper agrees with a 1000x tighter Dormand-Prince run",
          "[control][sim][stepper]") {
  ReducedPlantOptions tight = paperScenario().simulation.reduced;
  tight.stepper = ReducedStepper::Dopri5;
  tight.absolute_tolerance = tight.relative_tolerance = 1e-13;
  const Recorded truth = run(PlantKind::Reduced, 4.0, false, 1, &tight);
  REQUIRE(truth.result.complete);
  for (ReducedStepper stepper : {ReducedStepper::Dopri5, ReducedStepper::CashKarp54,
                                 ReducedStepper::BogackiShampine32, ReducedStepper::ShuOsher32}) {
    ReducedPlantOptions options = paperScenario().simulation.reduced;  // tolerance 1e-10
    options.stepper = stepper;
    const Recorded r = run(PlantKind::Reduced, 4.0, false, 1, &options);
    REQUIRE(r.result.complete);
    REQUIRE(r.steps.size() == truth.steps.size());
    double dp = 0.0, df = 0.0;
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      dp = std::max(dp, (r.steps[k].tool_position - truth.steps[k].tool_position).norm());
      df = std::max(df, (r.steps[k].tool_wrench - truth.steps[k].tool_wrench).norm());
    }
    INFO(stepperName(stepper) << ": max tool position difference " << dp << " m, h_e " << df
                              << " N");
    // 4 s spans the plunge, the contact onset and the first force leg. A wrong tableau (order
    // or error weights) is off by orders of magnitude more.
    CHECK(dp < 1e-8);
    CHECK(df < 1e-6);
  }
}

TEST_CASE("Reduced plant's step adjuster: odeint's step sizes, capped, without pow()",
          "[control][sim][stepper]") {
  const double eps = std::numeric_limits<double>::epsilon();
  for (int order : {2, 3, 5}) {
    double cap = 1e-3 * (1.0 + 1e-6);
    CappedStepAdjuster capped(&cap);
    const boost::numeric::odeint::default_step_adjuster<double, double> odeint_capped(cap);
    long cases = 0, at_cap = 0;
    double worst = 0.0;
    // dt from far below to above the cap, errors from tiny (growth 4.5x) to rejection
    for (double dt = 1e-5; dt < 1.3e-3; dt *= 1.07) {
      for (double error = 1e-9; error < 2.0; error *= 1.3) {
        const double expected = odeint_capped.increase_step(dt, error, order);
        const double got = capped.increase_step(dt, error, order);
        worst = std::max(worst, std::abs(got - expected) / cap);
        ++cases;
        if (got == cap) ++at_cap;
        if (error > 1.0)
          CHECK(capped.decrease_step(dt, error, order - 1) ==
                odeint_capped.decrease_step(dt, error, order - 1));
      }
    }
    INFO("order " << order << ": " << cases << " cases, " << at_cap << " at the cap, worst "
                  << worst / eps << " eps of the cap");
    CHECK(at_cap > cases / 10);  // the cap is reached (where the shortcut applies)
    CHECK(worst <= 4.0 * eps);   // pow() and the p-th power differ by rounding at the boundary
    // *cap == 0: odeint's uncapped adjustment exactly
    cap = 0.0;
    const boost::numeric::odeint::default_step_adjuster<double, double> odeint_free;
    for (double error : {1e-9, 1e-3, 0.3, 0.7})
      CHECK(capped.increase_step(2e-3, error, order) ==
            odeint_free.increase_step(2e-3, error, order));
  }
}

TEST_CASE("Closed loop with noise: same seed, same trajectory; other seed, other one",
          "[control][sim][noise]") {
  const Recorded a = run(PlantKind::Reduced, 1.0, true, 5);
  const Recorded b = run(PlantKind::Reduced, 1.0, true, 5);
  const Recorded c = run(PlantKind::Reduced, 1.0, true, 6);
  REQUIRE(a.steps.size() == b.steps.size());
  bool identical = true;
  for (std::size_t k = 0; k < a.steps.size(); ++k)
    identical = identical && a.steps[k].tool_position == b.steps[k].tool_position &&
                a.steps[k].measured_wrench == b.steps[k].measured_wrench;
  CHECK(identical);
  CHECK((a.steps.back().tool_position - c.steps.back().tool_position).norm() > 1e-6);
  // The sensor noise is on: measured and true h_e differ.
  CHECK((a.steps[10].measured_wrench - a.steps[10].tool_wrench).norm() > 0.0);
}

// Hidden (not in CTest: the reference takes minutes): the whole 200 s scenario on both plants.
// Run with `control_tests "[long]"`.
TEST_CASE("Closed loop: reduced and reference plants agree over the 200 s scenario",
          "[.][long][control][sim][reference]") {
  const double duration = paperScenario().simulation.duration;
  const Recorded a = run(PlantKind::Reduced, duration, false);
  const Recorded b = run(PlantKind::Reference, duration, false);
  REQUIRE(a.result.complete);
  REQUIRE(b.result.complete);
  const RunDifference d = maxDifference(a, b);
  WARN("200 s: max tool position difference "
       << d.tool_position << " m, max h_e difference " << d.tool_wrench << " N; wall "
       << a.result.wall_seconds << " s (reduced), " << b.result.wall_seconds << " s (reference)");
  CHECK(d.tool_position < 1e-6);
  CHECK(d.tool_wrench < 1e-4);
}

namespace {

/// Max |x_o - x_o^t| (position + orientation angle) over the plunge and over [0, T] when the
/// controller runs at `rate` on the reduced plant (noise off).
std::pair<double, double> targetDeviation(double rate, double T) {
  ClosedLoopScenario s = paperScenario();
  s.controller.rate = rate;
  control::CentralizedController controller(s.model, s.controller);
  ReducedPlant plant(s.model, s.simulation.reduced);
  plant.setInputFunction([&](double t, const ObjectState& state, CooperativeInput& in) {
    controller.fillInput(t, in);
    const Motion tool =
        rigidGraspMotion(Motion{state.pose, state.twist, Vec6::Zero()}, s.model.object.tool);
    in.tool_wrench = control::peelingToolWrench(s.environment, tool.pose, tool.twist);
  });
  ObjectState state = s.simulation.initial_state;
  const Motion tool0 =
      rigidGraspMotion(Motion{state.pose, state.twist, Vec6::Zero()}, s.model.object.tool);
  control::RasterTaskSupervisor supervisor(
      s.task, control::motionInFrame(s.controller.constraint_frame, tool0).pose);
  const double dt = controller.period();
  double worst = 0.0, worst_plunge = 0.0;
  const long steps = std::lround(T / dt);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * dt;
    if (k > 0) state = plant.objectState();
    const Motion tool =
        rigidGraspMotion(Motion{state.pose, state.twist, Vec6::Zero()}, s.model.object.tool);
    const Vec6 h_e = control::peelingToolWrench(s.environment, tool.pose, tool.twist);
    supervisor.update(t, control::motionInFrame(s.controller.constraint_frame, tool).pose.p);
    const control::ControllerOutput& out = controller.step(t, state, h_e, supervisor.reference());
    const double e = (state.pose.p - out.object_target.pose.p).norm() +
                     state.pose.q.angularDistance(out.object_target.pose.q);
    worst = std::max(worst, e);
    if (t < s.task.plunge_duration) worst_plunge = std::max(worst_plunge, e);
    if (k == 0) plant.initialize(t, state);
    plant.advanceTo((k + 1) * dt);
  }
  return {worst_plunge, worst};
}

}  // namespace

TEST_CASE("Closed loop: with a perfect model and no noise the object follows the target",
          "[control][sim]") {
  // design §5: the plant realizes xdd_o^t, so the object stays on the target state the
  // controller integrates. Exact while there is no contact force (the plunge); once the tool
  // cuts, the sensed h_e is held for a period while the true one changes with the tool's
  // speed, and the deviation this leaves is first order in the control period.
  const auto [plunge_1k, worst_1k] = targetDeviation(1000.0, 3.0);
  const auto [plunge_4k, worst_4k] = targetDeviation(4000.0, 3.0);
  INFO("max |x_o - x_o^t|: plunge " << plunge_1k << ", 3 s " << worst_1k << " at 1 kHz; plunge "
                                    << plunge_4k << ", 3 s " << worst_4k << " at 4 kHz");
  CHECK(plunge_1k < 1e-9);
  CHECK(plunge_4k < 1e-9);
  CHECK(worst_1k < 1e-3);
  CHECK(worst_4k < 0.5 * worst_1k);
}
