#include "coop/sim/scenario_sections.hpp"

#include <stdexcept>

namespace coop::sim {

using io::YamlValue;

namespace {

Vec6 readVec6OrScalar(const YamlValue& v) {
  if (v.isScalar()) return Vec6::Constant(io::readNonNegativeScalar(v));
  const Vec6 x = io::readVector<6>(v);
  for (int j = 0; j < 6; ++j)
    if (x[j] < 0.0) v.at(static_cast<std::size_t>(j)).fail("must be >= 0");
  return x;
}

Vec6 readNonNegativeVec6(const YamlValue& v) {
  const Vec6 x = io::readVector<6>(v);
  for (int j = 0; j < 6; ++j)
    if (x[j] < 0.0) v.at(static_cast<std::size_t>(j)).fail("must be >= 0");
  return x;
}

control::HybridImpedanceParameters readHic(const YamlValue& v) {
  v.refuseUnknownKeys({"force_axes", "mass", "damping", "stiffness"});
  control::HybridImpedanceParameters p;
  const YamlValue axes = v.at("force_axes");
  axes.requireSequenceOfSize(6, "booleans, one per axis [x, y, z, rx, ry, rz] of {C}");
  for (std::size_t j = 0; j < 6; ++j) p.force_axis[j] = io::readBool(axes.at(j));
  const YamlValue mass = v.at("mass");
  p.mass = io::readVector<6>(mass);
  for (int j = 0; j < 6; ++j)
    if (p.mass[j] <= 0.0) mass.at(static_cast<std::size_t>(j)).fail("must be positive");
  p.damping = readNonNegativeVec6(v.at("damping"));
  p.stiffness = readNonNegativeVec6(v.at("stiffness"));
  return p;
}

control::ControllerParameters readController(const YamlValue& v, int num_arms) {
  v.refuseUnknownKeys({"rate", "load_distribution", "distribution_weights", "hic"});
  control::ControllerParameters p;
  p.rate = io::readPositiveScalar(v.at("rate"));
  p.distribution = io::readEnum<control::LoadDistribution>(
      v.at("load_distribution"), {{"moore_penrose", control::LoadDistribution::MoorePenrose},
                                  {"weighted", control::LoadDistribution::Weighted}});
  if (const auto w = v.find("distribution_weights")) {
    w->requireSequenceOfSize(static_cast<std::size_t>(num_arms), "lists of 6 weights, one per arm");
    for (std::size_t i = 0; i < static_cast<std::size_t>(num_arms); ++i) {
      const YamlValue wi = w->at(i);
      const Vec6 d = io::readVector<6>(wi);
      for (int j = 0; j < 6; ++j)
        if (d[j] <= 0.0) wi.at(static_cast<std::size_t>(j)).fail("must be positive");
      p.distribution_weights.push_back(d.asDiagonal());
    }
  } else if (p.distribution == control::LoadDistribution::Weighted) {
    v.fail("load_distribution 'weighted' needs distribution_weights (one list of 6 per arm)");
  }
  p.hic = readHic(v.at("hic"));
  return p;
}

control::PeelingEnvironmentParameters readEnvironment(const YamlValue& v) {
  v.refuseUnknownKeys({"surface", "force_coefficient", "torque_coefficient", "normal_coefficient"});
  control::PeelingEnvironmentParameters p;
  const YamlValue surface = v.at("surface");
  surface.refuseUnknownKeys({"position", "rpy_deg", "orientation"});
  p.surface = io::readPose(surface);
  p.force_coefficient = io::readNonNegativeScalar(v.at("force_coefficient"));
  p.torque_coefficient = io::readNonNegativeScalar(v.at("torque_coefficient"));
  p.normal_coefficient = io::readOptional(v, "normal_coefficient", 0.0, io::readNonNegativeScalar);
  return p;
}

control::RasterTaskParameters readTask(const YamlValue& v) {
  v.refuseUnknownKeys({"plunge_duration", "depth", "rpy_deg", "force", "x_min", "x_max", "z_step"});
  control::RasterTaskParameters p;
  p.plunge_duration = io::readNonNegativeScalar(v.at("plunge_duration"));
  p.depth = io::readScalar(v.at("depth"));
  p.orientation = io::readOptional(v, "rpy_deg", Quat::Identity(), io::readRpyDeg);
  p.force = io::readPositiveScalar(v.at("force"));
  p.x_min = io::readScalar(v.at("x_min"));
  p.x_max = io::readScalar(v.at("x_max"));
  if (!(p.x_min < p.x_max)) v.at("x_min").fail("must be below task.x_max");
  p.z_step = io::readPositiveScalar(v.at("z_step"));
  return p;
}

ObjectState readObjectState(const YamlValue& v) {
  v.refuseUnknownKeys({"position", "orientation", "rpy_deg", "velocity", "angular_velocity"});
  ObjectState s;
  s.pose = io::readPose(v);
  s.twist.head<3>() = io::readVector<3>(v.at("velocity"));
  s.twist.tail<3>() = io::readVector<3>(v.at("angular_velocity"));
  return s;
}

AcceptanceParameters readAcceptance(const YamlValue& v) {
  v.refuseUnknownKeys({"settling_band", "settling_time", "overshoot", "force_window",
                       "force_tolerance", "path_tolerance"});
  AcceptanceParameters a;
  a.settling_band = io::readPositiveScalar(v.at("settling_band"));
  a.settling_time = io::readPositiveScalar(v.at("settling_time"));
  a.overshoot = io::readNonNegativeScalar(v.at("overshoot"));
  a.force_window = io::readNonNegativeScalar(v.at("force_window"));
  a.force_tolerance = io::readPositiveScalar(v.at("force_tolerance"));
  a.path_tolerance = io::readPositiveScalar(v.at("path_tolerance"));
  return a;
}

void readSimulation(const YamlValue& v, SimulationParameters& p, AcceptanceParameters& a) {
  v.refuseUnknownKeys({"start_time", "duration", "output_rate", "constraint_tolerance",
                       "initial_state", "reduced", "reference", "acceptance"});
  p.start_time = io::readOptional(v, "start_time", 0.0, io::readScalar);
  p.duration = io::readPositiveScalar(v.at("duration"));
  p.output_rate = io::readPositiveScalar(v.at("output_rate"));
  p.constraint_tolerance = io::readPositiveScalar(v.at("constraint_tolerance"));
  p.initial_state = readObjectState(v.at("initial_state"));
  const YamlValue reduced = v.at("reduced");
  reduced.refuseUnknownKeys(
      {"absolute_tolerance", "relative_tolerance", "initial_step", "stepper"});
  p.reduced.absolute_tolerance = io::readPositiveScalar(reduced.at("absolute_tolerance"));
  p.reduced.relative_tolerance = io::readPositiveScalar(reduced.at("relative_tolerance"));
  p.reduced.initial_step =
      io::readOptional(reduced, "initial_step", p.reduced.initial_step, io::readPositiveScalar);
  if (reduced.has("stepper")) {
    p.reduced.stepper = io::readEnum<ReducedStepper>(
        reduced.at("stepper"),
        {{stepperName(ReducedStepper::Dopri5), ReducedStepper::Dopri5},
         {stepperName(ReducedStepper::CashKarp54), ReducedStepper::CashKarp54},
         {stepperName(ReducedStepper::BogackiShampine32), ReducedStepper::BogackiShampine32},
         {stepperName(ReducedStepper::ShuOsher32), ReducedStepper::ShuOsher32}});
  }
  const YamlValue reference = v.at("reference");
  reference.refuseUnknownKeys({"accuracy", "constraint_tolerance"});
  // Simbody asserts (aborts) on a constraint tolerance above 1 and cannot reach an accuracy
  // below double precision: refused here, naming the key.
  p.reference.accuracy = io::readScalarWithin(reference.at("accuracy"), 1e-14, 0.5);
  p.reference.constraint_tolerance =
      io::readScalarWithin(reference.at("constraint_tolerance"), 1e-14, 1.0);
  a = readAcceptance(v.at("acceptance"));
}

NoiseParameters readNoise(const YamlValue& v) {
  v.refuseUnknownKeys({"enabled", "seed", "sample_time", "sensor_power", "disturbance_power"});
  NoiseParameters p;
  p.enabled = io::readBool(v.at("enabled"));
  const long long seed = io::readInteger(v.at("seed"));
  if (seed < 0) v.at("seed").fail("must be >= 0");
  p.seed = static_cast<std::uint64_t>(seed);
  p.sample_time = io::readPositiveScalar(v.at("sample_time"));
  p.sensor_power = readVec6OrScalar(v.at("sensor_power"));
  p.disturbance_power = readVec6OrScalar(v.at("disturbance_power"));
  return p;
}

}  // namespace

ClosedLoopScenario readClosedLoopScenario(const io::Scenario& scenario) {
  const YamlValue& root = scenario.document;
  ClosedLoopScenario s;
  s.model = scenario.model;
  s.controller = readController(root.at("controller"), s.model.numArms());
  s.environment = readEnvironment(root.at("environment"));
  s.controller.constraint_frame = s.environment.surface;  // one {C} for controller and wall
  s.task = readTask(root.at("task"));
  readSimulation(root.at("simulation"), s.simulation, s.acceptance);
  s.noise = readNoise(root.at("noise"));
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(scenario.path, "", e.what());
  }
  return s;
}

ClosedLoopScenario loadClosedLoopScenario(const std::string& path) {
  return readClosedLoopScenario(io::loadScenario(path));
}

}  // namespace coop::sim
