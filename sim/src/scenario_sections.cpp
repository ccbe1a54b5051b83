#include "coop/sim/scenario_sections.hpp"

#include <filesystem>
#include <stdexcept>

#include "coop/io/sha256.hpp"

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

control::AxisSelection readAxisSelection(const YamlValue& axes) {
  axes.requireSequenceOfSize(6, "booleans, one per axis [x, y, z, rx, ry, rz] of {C}");
  control::AxisSelection s{};
  for (std::size_t j = 0; j < 6; ++j) s[j] = io::readBool(axes.at(j));
  return s;
}

control::HybridImpedanceParameters readHic(const YamlValue& v) {
  v.refuseUnknownKeys({"force_axes", "mass", "damping", "stiffness"});
  control::HybridImpedanceParameters p;
  p.force_axis = readAxisSelection(v.at("force_axes"));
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

Pose readSurface(const YamlValue& v) {
  const YamlValue surface = v.at("surface");
  surface.refuseUnknownKeys({"position", "rpy_deg", "orientation"});
  return io::readPose(surface);
}

ContactType readContactType(const YamlValue& v) {
  if (!v.has("type")) return ContactType::Peeling;
  return io::readEnum<ContactType>(
      v.at("type"), {{contactTypeName(ContactType::Peeling), ContactType::Peeling},
                     {contactTypeName(ContactType::SpringDamper), ContactType::SpringDamper},
                     {contactTypeName(ContactType::None), ContactType::None}});
}

control::PeelingEnvironmentParameters readEnvironment(const YamlValue& v) {
  v.refuseUnknownKeys(
      {"type", "surface", "force_coefficient", "torque_coefficient", "normal_coefficient"});
  control::PeelingEnvironmentParameters p;
  p.surface = readSurface(v);
  p.force_coefficient = io::readNonNegativeScalar(v.at("force_coefficient"));
  p.torque_coefficient = io::readNonNegativeScalar(v.at("torque_coefficient"));
  p.normal_coefficient = io::readOptional(v, "normal_coefficient", 0.0, io::readNonNegativeScalar);
  return p;
}

control::SpringDamperParameters readSpringDamper(const YamlValue& v) {
  v.refuseUnknownKeys({"type", "surface", "stiffness", "damping", "friction", "viscous_friction",
                       "friction_coefficient", "slip_velocity"});
  control::SpringDamperParameters p;
  p.stiffness = io::readNonNegativeScalar(v.at("stiffness"));
  p.damping = io::readNonNegativeScalar(v.at("damping"));
  p.friction = io::readOptional(v, "friction", control::FrictionLaw::None, [](const YamlValue& f) {
    return io::readEnum<control::FrictionLaw>(f, {{"none", control::FrictionLaw::None},
                                                  {"viscous", control::FrictionLaw::Viscous},
                                                  {"coulomb", control::FrictionLaw::Coulomb}});
  });
  if (p.friction == control::FrictionLaw::Viscous)
    p.viscous_friction = io::readNonNegativeScalar(v.at("viscous_friction"));
  else if (v.has("viscous_friction"))
    v.at("viscous_friction").fail("only with friction: viscous");
  if (p.friction == control::FrictionLaw::Coulomb) {
    p.friction_coefficient = io::readNonNegativeScalar(v.at("friction_coefficient"));
    p.slip_velocity = io::readOptional(v, "slip_velocity", p.slip_velocity, io::readPositiveScalar);
  } else {
    for (const char* key : {"friction_coefficient", "slip_velocity"})
      if (v.has(key)) v.at(key).fail("only with friction: coulomb");
  }
  return p;
}

TaskType readTaskType(const YamlValue& v) {
  if (!v.has("type")) return TaskType::Raster;
  return io::readEnum<TaskType>(v.at("type"),
                                {{taskTypeName(TaskType::Raster), TaskType::Raster},
                                 {taskTypeName(TaskType::Waypoints), TaskType::Waypoints},
                                 {taskTypeName(TaskType::Trajectory), TaskType::Trajectory}});
}

control::SegmentEndCondition readEndCondition(const YamlValue& v) {
  v.refuseUnknownKeys({"axis", "above", "below", "distance"});
  using Kind = control::SegmentEndCondition::Kind;
  control::SegmentEndCondition c;
  if (v.has("distance")) {
    for (const char* key : {"axis", "above", "below"})
      if (v.has(key)) v.at(key).fail("give either distance or axis with above or below");
    c.kind = Kind::Within;
    c.value = io::readPositiveScalar(v.at("distance"));
    return c;
  }
  c.axis = io::readEnum<int>(v.at("axis"), {{"x", 0}, {"y", 1}, {"z", 2}});
  if (v.has("above") == v.has("below"))
    v.fail("give one of above or below (a threshold on the tool's ^C coordinate [m])");
  c.kind = v.has("above") ? Kind::Above : Kind::Below;
  c.value = io::readScalar(v.at(v.has("above") ? "above" : "below"));
  return c;
}

control::WaypointTaskParameters readWaypoints(const YamlValue& v) {
  v.refuseUnknownKeys({"type", "segments"});
  const YamlValue segments = v.at("segments");
  segments.requireSequence();
  if (segments.size() == 0) segments.fail("no segment: a waypoint task needs at least one");
  control::WaypointTaskParameters p;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    const YamlValue e = segments.at(k);
    e.refuseUnknownKeys(
        {"duration", "position", "rpy_deg", "orientation", "wrench", "force_axes", "until"});
    control::WaypointSegment s;
    s.duration = io::readPositiveScalar(e.at("duration"));
    s.sets_position = e.has("position");
    if (s.sets_position) s.position = io::readVector<3>(e.at("position"));
    s.sets_orientation = e.has("rpy_deg") || e.has("orientation");
    if (e.has("rpy_deg") && e.has("orientation"))
      e.at("orientation").fail("give rpy_deg or orientation, not both");
    if (e.has("rpy_deg")) s.orientation = io::readRpyDeg(e.at("rpy_deg"));
    if (e.has("orientation")) s.orientation = io::readQuaternion(e.at("orientation"));
    s.wrench = io::readOptional(e, "wrench", Vec6(Vec6::Zero()), io::readVector<6>);
    s.sets_force_axes = e.has("force_axes");
    if (s.sets_force_axes) s.force_axes = readAxisSelection(e.at("force_axes"));
    if (e.has("until")) s.until = readEndCondition(e.at("until"));
    p.segments.push_back(s);
  }
  return p;
}

control::RasterTaskParameters readTask(const YamlValue& v) {
  v.refuseUnknownKeys(
      {"type", "plunge_duration", "depth", "rpy_deg", "force", "x_min", "x_max", "z_step"});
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

/// `task.file` (relative to the scenario file's folder unless absolute) and its rows.
void readTrajectoryTask(const YamlValue& v, ClosedLoopScenario& s) {
  v.refuseUnknownKeys({"type", "file"});
  const YamlValue file = v.at("file");
  const std::string name = io::readString(file);
  if (name.empty()) file.fail("empty file name");
  s.trajectory_file = scenarioRelativePath(name, v.file());
  s.trajectory = readTrajectoryCsv(s.trajectory_file);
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
  reference.refuseUnknownKeys(
      {"accuracy", "constraint_tolerance", "integrator", "project_every_step", "grasp_joints"});
  // Simbody asserts (aborts) on a constraint tolerance above 1 and cannot reach an accuracy
  // below double precision: refused here, naming the key.
  p.reference.accuracy = io::readScalarWithin(reference.at("accuracy"), 1e-14, 0.5);
  p.reference.constraint_tolerance =
      io::readScalarWithin(reference.at("constraint_tolerance"), 1e-14, 1.0);
  if (reference.has("integrator")) {
    using RI = ReferenceIntegrator;
    p.reference.integrator =
        io::readEnum<RI>(reference.at("integrator"),
                         {{integratorName(RI::RungeKuttaMerson), RI::RungeKuttaMerson},
                          {integratorName(RI::RungeKutta3), RI::RungeKutta3},
                          {integratorName(RI::RungeKuttaFeldberg), RI::RungeKuttaFeldberg}});
  }
  p.reference.project_every_step = io::readOptional(reference, "project_every_step",
                                                    p.reference.project_every_step, io::readBool);
  if (reference.has("grasp_joints")) {
    using RG = ReferenceGraspJoints;
    p.reference.grasp_joints = io::readEnum<RG>(
        reference.at("grasp_joints"), {{graspJointsName(RG::Constraints), RG::Constraints},
                                       {graspJointsName(RG::Mobilizers), RG::Mobilizers}});
  }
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
  s.controller_model = scenario.controller_model;
  const YamlValue environment = root.at("environment");
  s.environment_type = readContactType(environment);
  if (s.environment_type == ContactType::Peeling) {
    s.environment = readEnvironment(environment);
  } else if (s.environment_type == ContactType::None) {
    environment.refuseUnknownKeys({"type", "surface"});  // {C} = {W} unless a surface is given
    if (environment.has("surface")) s.environment.surface = readSurface(environment);
  } else {
    s.environment.surface = readSurface(environment);
    s.spring_damper = readSpringDamper(environment);
  }
  s.controller.constraint_frame = s.environment.surface;  // one {C} for controller and wall
  const YamlValue task = root.at("task");
  s.task_type = readTaskType(task);
  if (s.task_type == TaskType::Raster)
    s.task = readTask(task);
  else if (s.task_type == TaskType::Waypoints)
    s.waypoints = readWaypoints(task);
  else
    readTrajectoryTask(task, s);
  readSimulation(root.at("simulation"), s.simulation, s.acceptance);
  s.noise = readNoise(root.at("noise"));
  try {
    validate(s);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(scenario.path, "", e.what());
  }
  return s;
}

std::string scenarioRelativePath(const std::string& name, const std::string& scenario_file) {
  namespace fs = std::filesystem;
  const fs::path given(name);
  return given.is_absolute() ? name : (fs::path(scenario_file).parent_path() / given).string();
}

std::string scenarioInputsSha256(const std::string& yaml_text, const std::string& trajectory_file) {
  if (trajectory_file.empty()) return io::sha256Hex(yaml_text);
  return io::sha256Hex(yaml_text + io::readInputFile(trajectory_file));
}

ClosedLoopScenario loadClosedLoopScenario(const std::string& path) {
  return readClosedLoopScenario(io::loadScenario(path));
}

}  // namespace coop::sim
