// Reference (Simbody, error-controlled RK-Merson with projection) versus reduced model (RK4
// with a small fixed step) along trajectories under the same time-varying inputs; the
// reference's constraint drift over long runs; the welds' power; energy conservation.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"
#include "coop/reference/reference_simulator.hpp"
#include "coop/verification/reference_results.hpp"
#include "random_system.hpp"
#include "reference_reduced_integrator.hpp"
#include "reference_systems.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

/// Rotation angle between two orientations (sign-invariant).
double rotationAngle(const Quat& a, const Quat& b) {
  const Quat d = a * b.conjugate();
  return 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

/// Smooth inputs: a desired object motion oscillating about x0 (consistent pose, twist and
/// acceleration), arm wrenches that carry the object's weight plus sinusoids, a tool wrench
/// that is a damper on the tool point's velocity (state dependent) plus a sinusoid, and smooth
/// disturbances on the object and the arms.
InputFunction smoothInputs(const CooperativeModel& model, const ObjectState& x0, unsigned seed) {
  Rng rng(seed);
  struct Params {
    Vec3 p0, amp, omega, phase;
    Quat q0;
    Vec3 axis;
    double theta_amp, theta_omega;
    std::vector<Vec6> h_mean, h_amp;
    Vec6 he_amp, dist_amp;
    double tool_damping, omega_f;
    Vec3 p_tool;
    double mass;
    Vec3 gravity;
  };
  auto p = std::make_shared<Params>();
  p->p0 = x0.pose.p;
  p->amp = randomVec3(rng, 0.3);
  p->omega = Vec3(uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0));
  p->phase = randomVec3(rng, 3.0);
  p->q0 = x0.pose.q;
  p->axis = randomVec3(rng, 1.0).normalized();
  p->theta_amp = uniform(rng, 0.1, 0.5);
  p->theta_omega = uniform(rng, 0.5, 1.5);
  const int n = model.numArms();
  for (int i = 0; i < n; ++i) {
    Vec6 mean = Vec6::Zero();
    mean.head<3>() = -model.object.mass * model.gravity / n;  // carry the weight
    p->h_mean.push_back(mean + randomVec6(rng, 2.0));
    p->h_amp.push_back(randomVec6(rng, 5.0));
  }
  p->he_amp = randomVec6(rng, 5.0);
  p->dist_amp = randomVec6(rng, 1.0);
  p->tool_damping = uniform(rng, 5.0, 30.0);
  p->omega_f = uniform(rng, 1.0, 3.0);
  p->p_tool = model.object.tool.p;
  return [p](double t, const ObjectState& x, CooperativeInput& in) {
    Motion& d = in.desired;
    for (int k = 0; k < 3; ++k) {
      const double arg = p->omega[k] * t + p->phase[k];
      d.pose.p[k] = p->p0[k] + p->amp[k] * std::sin(arg);
      d.twist[k] = p->amp[k] * p->omega[k] * std::cos(arg);
      d.acceleration[k] = -p->amp[k] * p->omega[k] * p->omega[k] * std::sin(arg);
    }
    const double th = p->theta_amp * std::sin(p->theta_omega * t);
    const double thd = p->theta_amp * p->theta_omega * std::cos(p->theta_omega * t);
    const double thdd =
        -p->theta_amp * p->theta_omega * p->theta_omega * std::sin(p->theta_omega * t);
    d.pose.q = Quat(Eigen::AngleAxisd(th, p->axis)) * p->q0;
    d.twist.tail<3>() = thd * p->axis;
    d.acceleration.tail<3>() = thdd * p->axis;
    const double s = std::sin(p->omega_f * t), c = std::cos(0.7 * p->omega_f * t);
    for (std::size_t i = 0; i < in.arm_wrenches.size(); ++i) {
      in.arm_wrenches[i] = p->h_mean[i] + s * p->h_amp[i];
      in.arm_disturbances[i] = 0.2 * c * p->h_amp[i];
    }
    // h_e: the tool pushes the environment with a damper on the tool point velocity.
    const Vec3 r_t = x.pose.q * p->p_tool;
    const Vec3 v_t = x.twist.head<3>() + x.twist.tail<3>().cross(r_t);
    in.tool_wrench = c * p->he_amp;
    in.tool_wrench.head<3>() += p->tool_damping * v_t;
    in.object_disturbance = s * c * p->dist_amp;
  };
}

struct TrajectoryComparison {
  double max_position_error = 0.0;
  double max_rotation_error = 0.0;
  double max_constraint_error = 0.0;
  double max_weld_power = 0.0;
  double max_relative_weld_power = 0.0;  ///< |P| / sum_i |h_i| |V_i|
  long samples = 0;
  double reference_seconds = 0.0;
  ReferenceIntegratorStatistics stats;
};

/// |P_weld| / sum_i |h_i| |V_i|: the weld power relative to the power scale of the grasp
/// wrenches at the bodies' speeds.
double relativeWeldPower(const ReferenceEvaluation& e, const ObjectState& x,
                         const CooperativeModel& model) {
  double scale = 0.0;
  for (int i = 0; i < model.numArms(); ++i) {
    const Vec6 V_i = shiftTwist(x.pose.q * model.arms[i].grasp.p, x.twist);
    scale += e.grasp_wrenches[i].norm() * V_i.norm();
  }
  return std::abs(e.weld_power) / std::max(scale, 1e-300);
}

TrajectoryComparison compareTrajectories(const CooperativeModel& model, const ObjectState& x0,
                                         const InputFunction& inputs, double duration,
                                         double sample_period,
                                         const ReferenceIntegratorOptions& options,
                                         double reduced_step) {
  ReferenceSimulator reference(model, options);
  reference.setInputFunction(inputs);
  reference.initialize(0.0, x0);
  ReducedRk4 reduced(model, inputs, reduced_step);
  reduced.initialize(0.0, x0);
  TrajectoryComparison r;
  const long n = std::lround(duration / sample_period);
  for (long k = 1; k <= n; ++k) {
    const double t = k * sample_period;
    const auto start = std::chrono::steady_clock::now();
    reference.advanceTo(t);
    r.reference_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    reduced.advanceTo(t);
    const ObjectState a = reference.getObjectState();
    const ObjectState b = reduced.state();
    r.max_position_error = std::max(r.max_position_error, (a.pose.p - b.pose.p).norm());
    r.max_rotation_error = std::max(r.max_rotation_error, rotationAngle(a.pose.q, b.pose.q));
    const ReferenceEvaluation e = reference.evaluate();
    r.max_constraint_error = std::max(r.max_constraint_error, e.constraint_error);
    r.max_weld_power = std::max(r.max_weld_power, std::abs(e.weld_power));
    r.max_relative_weld_power = std::max(r.max_relative_weld_power, relativeWeldPower(e, a, model));
    ++r.samples;
  }
  r.stats = reference.getStatistics();
  return r;
}

}  // namespace

TEST_CASE("reference and reduced trajectories agree over 10 s under time-varying inputs",
          "[reference][trajectory]") {
  ReferenceIntegratorOptions options;
  options.accuracy = 1e-10;
  options.constraint_tolerance = 1e-10;
  struct Case {
    std::string name;
    CooperativeModel model;
    ObjectState x0;
  };
  Rng rng(99);
  std::vector<Case> cases;
  cases.push_back({"paper N=3", paperModel(), paperStartState()});
  for (const auto& [n, aniso] :
       std::vector<std::pair<int, bool>>{{1, false}, {4, true}, {8, true}}) {
    CooperativeModel m = randomPhysicalModel(rng, n, aniso);
    ObjectState x0 = randomState(rng);
    x0.twist *= 0.5;
    cases.push_back(
        {"random N=" + std::to_string(n) + (aniso ? " anisotropic" : " isotropic"), m, x0});
  }
  nlohmann::json json_cases = nlohmann::json::array();
  double worst_p = 0.0, worst_r = 0.0;
  for (std::size_t c = 0; c < cases.size(); ++c) {
    const InputFunction inputs = smoothInputs(cases[c].model, cases[c].x0, 1000 + c);
    const TrajectoryComparison r =
        compareTrajectories(cases[c].model, cases[c].x0, inputs, 10.0, 0.05, options, 1e-3);
    std::cout << "[trajectory " << cases[c].name << "] max |dp| " << r.max_position_error
              << " m, max angle " << r.max_rotation_error << " rad, constraint "
              << r.max_constraint_error << ", weld power " << r.max_weld_power << " W (rel "
              << r.max_relative_weld_power << "), reference " << r.reference_seconds << " s, "
              << r.stats.steps_taken << " steps\n";
    json_cases.push_back({{"case", cases[c].name},
                          {"max_position_error_m", r.max_position_error},
                          {"max_rotation_error_rad", r.max_rotation_error},
                          {"max_constraint_error", r.max_constraint_error},
                          {"max_weld_power_W", r.max_weld_power},
                          {"max_relative_weld_power", r.max_relative_weld_power},
                          {"samples", r.samples},
                          {"reference_steps", r.stats.steps_taken}});
    worst_p = std::max(worst_p, r.max_position_error);
    worst_r = std::max(worst_r, r.max_rotation_error);
    CHECK(r.max_position_error <= 1e-7);
    CHECK(r.max_rotation_error <= 1e-7);
    CHECK(r.max_constraint_error <= options.constraint_tolerance);
    CHECK(r.max_relative_weld_power <= 1e-8);
  }
  writeResult("reference_trajectories.json",
              {{"check", "reference vs reduced trajectories, 10 s, smooth time-varying inputs"},
               {"duration_s", 10.0},
               {"sample_period_s", 0.05},
               {"reference_accuracy", options.accuracy},
               {"reference_constraint_tolerance", options.constraint_tolerance},
               {"reduced_integrator", "RK4, fixed step 1e-3 s"},
               {"tolerance_m", 1e-7},
               {"tolerance_rad", 1e-7},
               {"max_position_error_m", worst_p},
               {"max_rotation_error_rad", worst_r},
               {"cases", json_cases}});
}

namespace {

/// A sampled-data "controller" at a fixed rate: at each control instant it measures the object
/// and holds, until the next instant, a desired acceleration and arm wrenches that jump (PD on
/// a moving target plus a square wave). The tool wrench is a damper on the tool point velocity,
/// evaluated continuously. Both plants run the same law in closed loop on their own states.
struct HeldInputs {
  const CooperativeModel* model = nullptr;
  CooperativeInput held;
  Vec3 p_target0 = Vec3::Zero();

  void update(double t, const ObjectState& x) {
    const int n = model->numArms();
    const Vec3 p_target = p_target0 + Vec3(0.3 * std::sin(t), 0.2 * std::cos(1.3 * t), 0.0);
    const double square = std::sin(2.0 * M_PI * 3.0 * t) >= 0.0 ? 1.0 : -1.0;
    held.desired.pose.p = p_target;
    held.desired.pose.q = x.pose.q;
    held.desired.twist.setZero();
    held.desired.acceleration.head<3>() = -4.0 * (x.pose.p - p_target) - 4.0 * x.twist.head<3>();
    held.desired.acceleration.tail<3>() = -2.0 * x.twist.tail<3>();
    for (int i = 0; i < n; ++i) {
      held.arm_wrenches[i].setZero();
      held.arm_wrenches[i].head<3>() = -model->object.mass * model->gravity / n +
                                       Vec3(5.0 * square, -3.0 * square, 2.0 * square);
      held.arm_wrenches[i].tail<3>() = Vec3(0.5, -0.5, 1.0) * square;
    }
  }
  InputFunction function() {
    return [this](double, const ObjectState& x, CooperativeInput& in) {
      in.desired = held.desired;
      in.arm_wrenches = held.arm_wrenches;
      in.arm_disturbances = held.arm_disturbances;
      in.object_disturbance.setZero();
      const Vec3 r_t = x.pose.q * model->object.tool.p;
      in.tool_wrench.setZero();
      in.tool_wrench.head<3>() = 10.0 * (x.twist.head<3>() + x.twist.tail<3>().cross(r_t));
    };
  }
};

}  // namespace

TEST_CASE("zero-order-held inputs at 1 kHz: the reference is exact at every call boundary",
          "[reference][trajectory][zoh]") {
  const CooperativeModel model = paperModel();
  const ObjectState x0 = paperStartState();
  // Each integrator, projecting every step or only when the weld error needs it; the stages
  // per step show that the chosen integrator runs.
  struct Setting {
    ReferenceIntegrator integrator;
    bool project_every_step;
    double realizations_per_step;
  };
  const Setting setting = GENERATE(Setting{ReferenceIntegrator::RungeKuttaMerson, true, 5.0},
                                   Setting{ReferenceIntegrator::RungeKutta3, false, 3.0},
                                   Setting{ReferenceIntegrator::RungeKuttaFeldberg, false, 6.0});
  ReferenceIntegratorOptions options;
  options.accuracy = 1e-10;
  options.integrator = setting.integrator;
  options.project_every_step = setting.project_every_step;
  HeldInputs ref_in, red_in;
  for (HeldInputs* h : {&ref_in, &red_in}) {
    h->model = &model;
    h->held = CooperativeInput(model.numArms());
    h->p_target0 = x0.pose.p;
  }
  ReferenceSimulator reference(model, options);
  reference.setInputFunction(ref_in.function());
  ReducedRk4 reduced(model, red_in.function(), 2.5e-4);
  ref_in.update(0.0, x0);
  red_in.update(0.0, x0);
  reference.initialize(0.0, x0);
  reduced.initialize(0.0, x0);
  const double period = 1e-3;
  // 2 s with Merson; 0.5 s with the others (Runge-Kutta 3 needs several steps per period for
  // these brisk set-point moves).
  const long steps = setting.integrator == ReferenceIntegrator::RungeKuttaMerson ? 2000 : 500;
  double max_dp = 0.0, max_angle = 0.0, max_cons = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 1; k <= steps; ++k) {
    const double t = k * period;
    reference.advanceTo(t);
    reduced.advanceTo(t);
    REQUIRE(reference.getTime() == t);  // exact at the call boundary
    const ObjectState a = reference.getObjectState();
    const ObjectState b = reduced.state();
    max_dp = std::max(max_dp, (a.pose.p - b.pose.p).norm());
    max_angle = std::max(max_angle, rotationAngle(a.pose.q, b.pose.q));
    max_cons = std::max(max_cons, reference.getConstraintError());
    ref_in.update(t, a);
    red_in.update(t, b);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const ReferenceIntegratorStatistics st = reference.getStatistics();
  std::cout << "[ZOH 1 kHz, paper N=3, " << steps * period << " s, "
            << integratorName(setting.integrator)
            << (setting.project_every_step ? ", projecting every step" : "") << "] max |dp| "
            << max_dp << " m, max angle " << max_angle << " rad, constraint " << max_cons << ", "
            << st.steps_taken << " steps, " << seconds << " s wall (" << 1e6 * seconds / steps
            << " us per advanceTo), " << st.realizations << " realizations, " << st.projections
            << " projections\n";
  if (setting.integrator == ReferenceIntegrator::RungeKuttaMerson)
    writeResult("reference_zoh_1khz.json",
                {{"check", "zero-order-held inputs at 1 kHz, reference vs reduced, closed loop"},
                 {"duration_s", 2.0},
                 {"max_position_error_m", max_dp},
                 {"max_rotation_error_rad", max_angle},
                 {"max_constraint_error", max_cons},
                 {"reference_steps", st.steps_taken},
                 {"us_per_advance", 1e6 * seconds / steps}});
  CHECK(max_dp <= 1e-7);
  CHECK(max_angle <= 1e-7);
  CHECK(max_cons <= options.constraint_tolerance);
  // Realizations per step: the integrator's stages (a rejected step adds a few).
  CHECK(static_cast<double>(st.realizations) / st.steps_taken <=
        setting.realizations_per_step + 0.05);
  CHECK(static_cast<double>(st.realizations) / st.steps_taken >=
        setting.realizations_per_step - 0.05);
  if (!setting.project_every_step) CHECK(st.projections < st.steps_taken / 10);
}

TEST_CASE("over 100 s the reference's constraint error stays below its tolerance",
          "[reference][trajectory][long]") {
  const CooperativeModel model = paperModel();
  const ObjectState x0 = paperStartState();
  ReferenceIntegratorOptions options;
  options.accuracy = 1e-8;
  options.constraint_tolerance = 1e-10;
  ReferenceSimulator reference(model, options);
  reference.setInputFunction(smoothInputs(model, x0, 4242));
  reference.initialize(0.0, x0);
  double max_cons = 0.0, max_rel_power = 0.0;
  long samples = 0;
  for (long k = 1; k <= 10000; ++k) {
    reference.advanceTo(0.01 * k);
    const ReferenceEvaluation e = reference.evaluate();
    max_cons = std::max(max_cons, e.constraint_error);
    max_rel_power =
        std::max(max_rel_power, relativeWeldPower(e, reference.getObjectState(), model));
    ++samples;
  }
  const ReferenceIntegratorStatistics st = reference.getStatistics();
  std::cout << "[100 s, paper N=3] max constraint error " << max_cons << " (tolerance "
            << options.constraint_tolerance << "), max relative weld power " << max_rel_power
            << ", " << st.steps_taken << " steps, " << st.projections << " projections\n";
  writeResult("reference_constraint_drift.json",
              {{"check", "reference constraint error over 100 s (paper N=3, smooth inputs)"},
               {"duration_s", 100.0},
               {"samples", samples},
               {"constraint_tolerance", options.constraint_tolerance},
               {"max_constraint_error", max_cons},
               {"max_relative_weld_power", max_rel_power},
               {"steps", st.steps_taken},
               {"projections", st.projections}});
  CHECK(reference.getTime() == 100.0);
  CHECK(max_cons <= options.constraint_tolerance);
  CHECK(max_rel_power <= 1e-8);
}

TEST_CASE("without damping or inputs the reference conserves energy",
          "[reference][trajectory][energy]") {
  // D_i = 0, constant desired pose, no h_i^d, h_e or disturbances, isotropic springs: the
  // total energy (kinetic + gravity + springs) is an invariant of the plant.
  CooperativeModel model = paperModel();
  for (ArmParameters& arm : model.arms) {
    arm.damping.setZero();
    arm.rot_damping.setZero();
  }
  ObjectState x0 = paperStartState();
  x0.twist << 0.3, -0.2, 0.1, 0.2, 0.4, -0.3;
  CooperativeInput constant(model.numArms());
  constant.desired.pose.p = x0.pose.p + Vec3(0.2, -0.1, 0.3);
  constant.desired.pose.q = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  ReferenceIntegratorOptions options;
  options.accuracy = 1e-10;
  ReferenceSimulator reference(model, options);
  reference.setInputFunction(
      [constant](double, const ObjectState&, CooperativeInput& in) { in = constant; });
  reference.initialize(0.0, x0);
  const double e0 = reference.getTotalEnergy();
  double max_drift = 0.0, max_rel_power = 0.0;
  for (long k = 1; k <= 200; ++k) {
    reference.advanceTo(0.1 * k);
    max_drift = std::max(max_drift, std::abs(reference.getTotalEnergy() - e0));
    max_rel_power = std::max(
        max_rel_power, relativeWeldPower(reference.evaluate(), reference.getObjectState(), model));
  }
  std::cout << "[energy, paper N=3 undamped, 20 s] E0 = " << e0 << " J, max |E - E0| " << max_drift
            << " J (rel " << max_drift / std::abs(e0) << ")\n";
  writeResult("reference_energy.json",
              {{"check", "energy conservation of the undamped reference, 20 s"},
               {"initial_energy_J", e0},
               {"max_energy_drift_J", max_drift},
               {"max_relative_energy_drift", max_drift / std::abs(e0)},
               {"max_relative_weld_power", max_rel_power}});
  CHECK(max_drift <= 1e-8 * std::abs(e0));
  CHECK(max_rel_power <= 1e-8);
}

TEST_CASE("the reference simulator refuses misuse", "[reference][trajectory]") {
  const CooperativeModel model = paperModel();
  ReferenceSimulator sim(model);
  CHECK_THROWS_WITH(sim.initialize(0.0, paperStartState()), Catch::Contains("setInputFunction"));
  CHECK_THROWS_WITH(sim.advanceTo(1.0), Catch::Contains("initialize"));
  sim.setInputFunction([](double, const ObjectState&, CooperativeInput&) {});
  sim.initialize(0.0, paperStartState());
  sim.advanceTo(0.01);
  CHECK_THROWS_WITH(sim.advanceTo(0.0), Catch::Contains("before the current time"));
  // An input function that sizes the inputs wrongly is reported with the time.
  sim.setInputFunction(
      [](double, const ObjectState&, CooperativeInput& in) { in.arm_wrenches.resize(1); });
  CHECK_THROWS_WITH(sim.advanceTo(0.02), Catch::Contains("one entry per arm"));
  ReferenceIntegratorOptions bad;
  bad.accuracy = 0.0;
  CHECK_THROWS_WITH(ReferenceSimulator(model, bad), Catch::Contains("accuracy"));
  // Anisotropic rotational stiffness has no potential: the energy is refused, not faked.
  CooperativeModel aniso = model;
  aniso.arms[0].rot_stiffness = Vec3(1.0, 2.0, 3.0).asDiagonal();
  ReferenceSimulator sim2(aniso);
  sim2.setInputFunction([](double, const ObjectState&, CooperativeInput&) {});
  sim2.initialize(0.0, paperStartState());
  CHECK_THROWS_WITH(sim2.getTotalEnergy(), Catch::Contains("rot_stiffness"));
}
