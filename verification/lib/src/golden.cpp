// Golden-trajectory regression (golden.hpp): the built-in cases, the simulation of a case
// (sim::makePlant; scenario cases through sim::runClosedLoop), the CSV and manifest files, and
// the comparison.
#include "coop/verification/golden.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "check_util.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/sha256.hpp"
#include "coop/io/yaml_read.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/sim/simulation.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/data_directory.hpp"
#include "coop/verification/report.hpp"
#include "random_system.hpp"
#include "reference_systems.hpp"

namespace coop::verification {

namespace fs = std::filesystem;
using sim::writeFileAtomically;
using json = nlohmann::ordered_json;
using detail::sci;

constexpr const char* kManifestFormat = "coop golden manifest 2";

GoldenTolerances goldenDefaultTolerances() {
  return {{"time", 1e-12},  // the sample times themselves
          {"position", 1e-9},
          {"orientation", 1e-9},
          {"velocity", 1e-8},
          {"wrench", 1e-6}};
}

std::string goldenColumnGroup(const std::string& unit) {
  if (unit == "s") return "time";
  if (unit == "m") return "position";
  if (unit == "1") return "orientation";
  if (unit == "m/s" || unit == "rad/s") return "velocity";
  if (unit == "N" || unit == "N m") return "wrench";
  throw std::invalid_argument("no golden column group for the unit '" + unit + "'");
}

std::string goldenToleranceRationale() {
  return "absolute, per column group (defaults): 1e-9 m (position) and 1e-9 on quaternion "
         "components (orientation), 1e-8 m/s and rad/s (velocity), 1e-6 N and N m (wrench), "
         "1e-12 s (time). The reference plant is deterministic on one machine and build, but a "
         "compiler or flag change perturbs rounding (1e-16) and with it the error-controlled "
         "integrator's step sequence (accuracy 1e-10): the trajectories then differ by the "
         "integration error, not by the rounding. The tolerances sit about 100x above the "
         "integration error (the reference against itself at a 100x tighter accuracy, and the "
         "independent reduced plant against the reference, differ by ~1e-11 m) and far below a "
         "change of the physics.";
}

std::string defaultGoldenDirectory() {
  return fixturePath("golden");
}

namespace {

// ---------------------------------------------------------------------------------------
// Definitions as JSON (every digit: nlohmann writes doubles round-trip)

json vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v(i));
  return j;
}

json mat(const Mat3& m) {
  json j = json::array();
  for (int r = 0; r < 3; ++r) j.push_back(vec(m.row(r).transpose()));
  return j;
}

/// Quaternion as [w, x, y, z] (design §2: scalar first in files).
json quat(const Quat& q) {
  return json::array({q.w(), q.x(), q.y(), q.z()});
}

json pose(const Pose& p) {
  return json{{"position", vec(p.p)}, {"orientation", quat(p.q)}};
}

const json& key(const json& j, const char* name, const std::string& where) {
  if (!j.contains(name)) throw io::InputError(where, name, "missing in the golden case definition");
  return j.at(name);
}

template <int N>
Eigen::Matrix<double, N, 1> readVec(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != N)
    throw io::InputError(where, "vector", "expected " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = j.at(i).get<double>();
  return v;
}

Mat3 readMat(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) throw io::InputError(where, "matrix", "expected 3 rows of 3");
  Mat3 m;
  for (int r = 0; r < 3; ++r) m.row(r) = readVec<3>(j.at(r), where).transpose();
  return m;
}

Quat readQuat(const json& j, const std::string& where) {
  const Eigen::Vector4d v = readVec<4>(j, where);
  return Quat(v(0), v(1), v(2), v(3));
}

Pose readPose(const json& j, const std::string& where) {
  Pose p;
  p.p = readVec<3>(key(j, "position", where), where);
  p.q = readQuat(key(j, "orientation", where), where);
  return p;
}

json modelJson(const CooperativeModel& model) {
  json arms = json::array();
  for (const ArmParameters& a : model.arms)
    arms.push_back(json{{"name", a.name},
                        {"grasp", pose(a.grasp)},
                        {"mass", a.mass},
                        {"inertia", mat(a.inertia)},
                        {"damping", mat(a.damping)},
                        {"stiffness", mat(a.stiffness)},
                        {"rot_damping", mat(a.rot_damping)},
                        {"rot_stiffness", mat(a.rot_stiffness)}});
  return json{{"gravity", vec(model.gravity)},
              {"object",
               {{"mass", model.object.mass},
                {"inertia", mat(model.object.inertia)},
                {"tool", pose(model.object.tool)}}},
              {"arms", arms}};
}

CooperativeModel readModel(const json& j, const std::string& where) {
  ObjectParameters object;
  const json& o = key(j, "object", where);
  object.mass = key(o, "mass", where).get<double>();
  object.inertia = readMat(key(o, "inertia", where), where);
  object.tool = readPose(key(o, "tool", where), where);
  std::vector<ArmParameters> arms;
  for (const json& a : key(j, "arms", where)) {
    ArmParameters arm;
    arm.name = key(a, "name", where).get<std::string>();
    arm.grasp = readPose(key(a, "grasp", where), where);
    arm.mass = key(a, "mass", where).get<double>();
    arm.inertia = readMat(key(a, "inertia", where), where);
    arm.damping = readMat(key(a, "damping", where), where);
    arm.stiffness = readMat(key(a, "stiffness", where), where);
    arm.rot_damping = readMat(key(a, "rot_damping", where), where);
    arm.rot_stiffness = readMat(key(a, "rot_stiffness", where), where);
    arms.push_back(arm);
  }
  try {
    return makeCooperativeModel(object, arms, readVec<3>(key(j, "gravity", where), where));
  } catch (const std::invalid_argument& e) {
    throw io::InputError(where, "model", e.what());
  }
}

std::vector<GoldenColumn> columns(const std::vector<std::pair<std::string, std::string>>& spec,
                                  const GoldenTolerances& tolerances) {
  std::vector<GoldenColumn> c;
  for (const auto& [name, unit] : spec) {
    const std::string group = goldenColumnGroup(unit);
    c.push_back({name, unit, group, tolerances.at(group)});
  }
  return c;
}

// ---------------------------------------------------------------------------------------
// The smooth-input case: x_o^d(t) = x_0^d + amplitude sin(omega t) (translation), rotation by
// beta sin(omega t) about a fixed world axis u; xd and xdd are the exact derivatives.

struct SmoothInput {
  Pose centre;
  Vec3 amplitude = Vec3::Zero();
  double omega = 1.0;
  Vec3 axis = Vec3::UnitX();
  double beta = 0.0;
  std::vector<Vec6> arm_wrenches;

  /// x_o^d, xd_o^d, xdd_o^d at t.
  Motion desired(double t) const {
    Motion m;
    const double s = std::sin(omega * t), c = std::cos(omega * t);
    m.pose.p = centre.p + amplitude * s;
    m.pose.q = Quat(Eigen::AngleAxisd(beta * s, axis)) * centre.q;
    m.twist << amplitude * omega * c, axis * beta * omega * c;
    m.acceleration << -amplitude * omega * omega * s, -axis * beta * omega * omega * s;
    return m;
  }
};

SmoothInput readSmoothInput(const json& j, const std::string& where) {
  SmoothInput in;
  in.centre = readPose(key(j, "centre", where), where);
  in.amplitude = readVec<3>(key(j, "amplitude", where), where);
  in.omega = key(j, "omega", where).get<double>();
  in.axis = readVec<3>(key(j, "axis", where), where);
  in.beta = key(j, "beta", where).get<double>();
  for (const json& h : key(j, "arm_wrenches", where))
    in.arm_wrenches.push_back(readVec<6>(h, where));
  return in;
}

const std::vector<std::pair<std::string, std::string>>& stateColumns() {
  static const std::vector<std::pair<std::string, std::string>> c = {
      {"t", "s"},     {"p_x", "m"},     {"p_y", "m"},     {"p_z", "m"},    {"q_w", "1"},
      {"q_x", "1"},   {"q_y", "1"},     {"q_z", "1"},     {"v_x", "m/s"},  {"v_y", "m/s"},
      {"v_z", "m/s"}, {"w_x", "rad/s"}, {"w_y", "rad/s"}, {"w_z", "rad/s"}};
  return c;
}

std::vector<double> stateRow(double t, const ObjectState& s) {
  return {t,
          s.pose.p.x(),
          s.pose.p.y(),
          s.pose.p.z(),
          s.pose.q.w(),
          s.pose.q.x(),
          s.pose.q.y(),
          s.pose.q.z(),
          s.twist(0),
          s.twist(1),
          s.twist(2),
          s.twist(3),
          s.twist(4),
          s.twist(5)};
}

GoldenTrajectory simulateSmoothInput(const GoldenCase& c, double until) {
  const std::string where = "golden case " + c.name;
  const json& d = c.definition;
  const CooperativeModel model = readModel(key(d, "model", where), where);
  const SmoothInput input = readSmoothInput(key(d, "input", where), where);
  if (static_cast<int>(input.arm_wrenches.size()) != model.numArms())
    throw io::InputError(where, "arm_wrenches", "needs one wrench per arm");
  ObjectState state;
  state.pose = readPose(key(key(d, "initial_state", where), "pose", where), where);
  state.twist = readVec<6>(key(key(d, "initial_state", where), "twist", where), where);
  const double duration = c.duration;
  const double rate = c.rate;
  sim::ReferencePlantOptions options;
  options.accuracy = key(d, "accuracy", where).get<double>();
  options.constraint_tolerance = key(d, "constraint_tolerance", where).get<double>();
  auto plant =
      sim::makePlant(sim::PlantKind::Reference, model, sim::ReducedPlantOptions{}, options);
  plant->setInputFunction([&input](double t, const ObjectState&, CooperativeInput& in) {
    in.desired = input.desired(t);
    for (std::size_t i = 0; i < input.arm_wrenches.size(); ++i)
      in.arm_wrenches[i] = input.arm_wrenches[i];
  });
  plant->initialize(0.0, state);
  GoldenTrajectory g;
  g.name = c.name;
  g.columns = columns(stateColumns(), c.tolerances);
  const double end = until < 0.0 ? duration : std::min(until, duration);
  const long samples = std::lround(end * rate);
  for (long k = 0; k <= samples; ++k) {
    const double t = k / rate;
    plant->advanceTo(t);
    g.rows.push_back(stateRow(t, plant->objectState()));
  }
  return g;
}

// ---------------------------------------------------------------------------------------
// The scenario case: the closed loop through sim::runClosedLoop, noise off.

const std::vector<std::pair<std::string, std::string>>& scenarioColumns() {
  static const std::vector<std::pair<std::string, std::string>> c = {
      {"t", "s"},        {"tool_x", "m"},   {"tool_y", "m"}, {"tool_z", "m"}, {"object_x", "m"},
      {"object_y", "m"}, {"object_z", "m"}, {"q_w", "1"},    {"q_x", "1"},    {"q_y", "1"},
      {"q_z", "1"},      {"h_e_fx", "N"},   {"h_e_fy", "N"}, {"h_e_fz", "N"}, {"h_e_tx", "N m"},
      {"h_e_ty", "N m"}, {"h_e_tz", "N m"}};
  return c;
}

sim::PlantKind plantKind(const std::string& name, const std::string& where) {
  if (name == "reference") return sim::PlantKind::Reference;
  if (name == "reduced") return sim::PlantKind::Reduced;
  throw io::InputError(where, "plant", "'" + name + "' is neither reference nor reduced");
}

/// The row stride for `rate` within the scenario's output rate.
long sampleStride(const sim::ClosedLoopScenario& scenario, double rate, const std::string& where,
                  const std::string& option) {
  const double output_rate = scenario.simulation.output_rate;
  const long stride = rate > 0.0 ? std::lround(output_rate / rate) : 0;
  if (stride < 1 || std::abs(stride * rate - output_rate) > 1e-9)
    throw io::InputError(where, option,
                         "the rate must divide the scenario's output rate of " +
                             std::to_string(output_rate) + " Hz");
  return stride;
}

GoldenTrajectory simulateScenario(const GoldenCase& c, const std::string& directory, double until) {
  const std::string path = (fs::path(directory) / c.scenario).lexically_normal().string();
  const sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(path);
  const std::string where = (fs::path(directory) / "manifest.json").string();
  const long stride = sampleStride(scenario, c.rate, where, "cases." + c.name + ".sampling.rate");
  auto plant = sim::makeScenarioPlant(plantKind(c.plant, where), scenario, path);
  sim::RunOptions options;
  options.duration = until < 0.0 ? c.duration : std::min(until, c.duration);
  options.noise = false;
  const sim::RunResult result = sim::runClosedLoop(scenario, *plant, options);
  if (!result.complete)
    throw std::runtime_error("golden case " + c.name + ": the run stopped: " + result.failure);
  GoldenTrajectory g;
  g.name = c.name;
  g.columns = columns(scenarioColumns(), c.tolerances);
  for (std::size_t k = 0; k < result.samples.size(); k += static_cast<std::size_t>(stride)) {
    const sim::TrajectorySample& s = result.samples[k];
    std::vector<double> row = {s.t,
                               s.tool_position.x(),
                               s.tool_position.y(),
                               s.tool_position.z(),
                               s.object.p.x(),
                               s.object.p.y(),
                               s.object.p.z(),
                               s.object.q.w(),
                               s.object.q.x(),
                               s.object.q.y(),
                               s.object.q.z()};
    for (int i = 0; i < 6; ++i) row.push_back(s.tool_wrench(i));
    g.rows.push_back(row);
  }
  return g;
}

// ---------------------------------------------------------------------------------------
// Files

std::string csvText(const GoldenTrajectory& g, const GoldenCase& c) {
  std::string text = "# coop golden trajectory " + c.name + ": " + c.description + "\n# units:";
  for (const GoldenColumn& col : g.columns) text += " " + col.name + " [" + col.unit + "]";
  text += "\n";
  for (std::size_t i = 0; i < g.columns.size(); ++i) text += (i ? "," : "") + g.columns[i].name;
  text += "\n";
  char buffer[40];
  for (const std::vector<double>& row : g.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::snprintf(buffer, sizeof buffer, "%.17g", row[i]);
      if (i) text += ',';
      text += buffer;
    }
    text += '\n';
  }
  return text;
}

std::vector<std::vector<double>> readCsvRows(const std::string& path,
                                             const std::vector<GoldenColumn>& columns) {
  if (!fs::is_regular_file(path))
    throw io::InputError(path, "",
                         "missing (named by the manifest; coop golden update "
                         "re-records it)");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw io::InputError(path, "", "cannot be read");
  std::ostringstream whole;
  whole << file.rdbuf();
  const std::string content = whole.str();
  if (!content.empty() && content.back() != '\n')
    throw io::InputError(path, "", "truncated: the last row has no line end");
  std::istringstream in(content);
  std::string line;
  bool header = false;
  std::vector<std::vector<double>> rows;
  long line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (!header) {
      header = true;
      if (fields.size() != columns.size())
        throw io::InputError(path, "header",
                             "has " + std::to_string(fields.size()) +
                                 " columns, the manifest names " + std::to_string(columns.size()));
      for (std::size_t i = 0; i < fields.size(); ++i)
        if (fields[i] != columns[i].name)
          throw io::InputError(
              path, "header", "column " + fields[i] + " where the manifest has " + columns[i].name);
      continue;
    }
    if (fields.size() != columns.size())
      throw io::InputError(path, "line " + std::to_string(line_number),
                           "has " + std::to_string(fields.size()) + " fields, expected " +
                               std::to_string(columns.size()) + " (truncated row?)");
    std::vector<double> row;
    for (const std::string& f : fields) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0')
        throw io::InputError(path, "line " + std::to_string(line_number),
                             "'" + f + "' is not a number");
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  if (!header) throw io::InputError(path, "header", "missing");
  return rows;
}

double positiveNumber(const json& j, const char* name, const std::string& where,
                      const std::string& path) {
  const json& v = key(j, name, where);
  if (!v.is_number() || !(v.get<double>() > 0.0) || !std::isfinite(v.get<double>()))
    throw io::InputError(where, path + name, "must be a positive number");
  return v.get<double>();
}

std::string text(const json& j, const char* name, const std::string& where,
                 const std::string& path) {
  const json& v = key(j, name, where);
  if (!v.is_string()) throw io::InputError(where, path + name, "must be a string");
  return v.get<std::string>();
}

GoldenCase readCase(const json& f, const std::string& where, std::size_t index) {
  const std::string at = "cases[" + std::to_string(index) + "].";
  if (!f.is_object()) throw io::InputError(where, at, "must be an object");
  GoldenCase c;
  c.name = text(f, "name", where, at);
  c.description = f.value("description", std::string());
  c.kind = text(f, "kind", where, at);
  const json& sampling = key(f, "sampling", where);
  c.duration = positiveNumber(sampling, "duration", where, at + "sampling.");
  c.rate = positiveNumber(sampling, "rate", where, at + "sampling.");
  const json& tolerances = key(f, "tolerances", where);
  for (auto& [group, value] : c.tolerances) {
    if (!tolerances.contains(group)) continue;
    if (!tolerances.at(group).is_number() || !(tolerances.at(group).get<double>() >= 0.0))
      throw io::InputError(where, at + "tolerances." + group, "must be a number >= 0");
    value = tolerances.at(group).get<double>();
  }
  c.command = f.value("command", std::string());
  c.revision = f.value("revision", std::string());
  c.date = f.value("date", std::string());
  if (c.kind == "scenario") {
    c.scenario = text(f, "scenario", where, at);
    c.scenario_sha256 = text(f, "scenario_sha256", where, at);
    c.plant = text(f, "plant", where, at);
    plantKind(c.plant, where);
  } else if (c.kind == "smooth_input") {
    c.definition = key(f, "definition", where);
  } else {
    throw io::InputError(where, at + "kind",
                         "'" + c.kind + "' is neither scenario nor smooth_input");
  }
  return c;
}

json caseJson(const GoldenCase& c, const GoldenTrajectory& g) {
  json cols = json::array();
  for (const GoldenColumn& col : g.columns)
    cols.push_back(json{{"name", col.name}, {"unit", col.unit}, {"group", col.group}});
  json tolerances;
  for (const auto& [group, value] : c.tolerances) tolerances[group] = value;
  json j{{"name", c.name},
         {"file", c.name + ".csv"},
         {"description", c.description},
         {"kind", c.kind}};
  if (c.kind == "scenario") {
    j["scenario"] = c.scenario;
    j["scenario_sha256"] = c.scenario_sha256;
    j["plant"] = c.plant;
  }
  j["sampling"] = json{{"duration", c.duration}, {"rate", c.rate}, {"rows", g.rows.size()}};
  j["tolerances"] = tolerances;
  j["command"] = c.command;
  j["revision"] = c.revision;
  j["date"] = c.date;
  j["columns"] = cols;
  if (c.kind == "smooth_input") j["definition"] = c.definition;
  return j;
}

}  // namespace

std::vector<GoldenCase> generateGoldenCases(const std::string& directory) {
  std::vector<GoldenCase> cases;
  {
    GoldenRecordOptions options;
    options.name = "paper_reference_20s";
    options.duration = 20.0;
    GoldenCase c = makeScenarioCase(fixturePath("paper_peeling.yaml"), directory, options);
    c.description =
        "the paper's scenario (paper_peeling.yaml), closed loop on the reference plant, "
        "noise off, the first 20 s, sampled at 10 Hz: tool position, object pose, h_e";
    cases.push_back(c);
  }
  const int arm_counts[] = {1, 2, 4};
  for (const int n : arm_counts) {
    Rng rng(7000 + static_cast<std::uint64_t>(n));
    const CooperativeModel model = randomPhysicalModel(rng, n, /*anisotropic=*/true);
    ObjectState state;
    state.pose.p = randomVec3(rng, 1.0);
    state.pose.q = randomQuat(rng);
    state.twist = randomVec6(rng, 0.3);
    json wrenches = json::array();
    for (int i = 0; i < n; ++i) wrenches.push_back(vec(randomVec6(rng, 5.0)));
    Pose centre;
    centre.p = state.pose.p + randomVec3(rng, 0.1);
    centre.q = state.pose.q;
    const Vec3 axis = randomVec3(rng, 1.0).normalized();
    GoldenCase c;
    c.name = "random_n" + std::to_string(n) + "_smooth";
    c.kind = "smooth_input";
    c.duration = 2.0;
    c.rate = 50.0;
    c.description = "random anisotropic system with N = " + std::to_string(n) +
                    " arms and random grasps (seed " + std::to_string(7000 + n) +
                    "), reference plant, smooth sinusoidal x_o^d and constant h_i^d, 2 s at 50 Hz: "
                    "object pose and twist";
    c.command = "coop golden update";
    c.definition =
        json{{"seed", 7000 + n},
             {"accuracy", 1e-10},
             {"constraint_tolerance", 1e-12},
             {"model", modelJson(model)},
             {"initial_state", {{"pose", pose(state.pose)}, {"twist", vec(state.twist)}}},
             {"input",
              {{"centre", pose(centre)},
               {"amplitude", vec(randomVec3(rng, 0.2))},
               {"omega", uniform(rng, 2.0, 6.0)},
               {"axis", vec(axis)},
               {"beta", uniform(rng, 0.1, 0.4)},
               {"arm_wrenches", wrenches}}}};
    cases.push_back(c);
  }
  return cases;
}

std::string scenarioInputsSha256(const std::string& scenario_path) {
  const sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(scenario_path);
  return sim::scenarioInputsSha256(
      io::readInputFile(scenario_path),
      scenario.task_type == sim::TaskType::Trajectory ? scenario.trajectory_file : "");
}

GoldenCase makeScenarioCase(const std::string& scenario_path, const std::string& directory,
                            const GoldenRecordOptions& options) {
  if (!fs::is_regular_file(scenario_path)) throw io::InputError(scenario_path, "", "is not a file");
  const sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(scenario_path);
  // What the plant refuses (e.g. Simbody), before anything is simulated or written.
  sim::makeScenarioPlant(plantKind(options.plant, "--plant"), scenario, scenario_path);
  if (!(options.rate > 0.0)) throw io::InputError("--rate", "", "must be positive");
  sampleStride(scenario, options.rate, "--rate", "");
  if (options.duration >= 0.0 && !(options.duration > 0.0))
    throw io::InputError("--duration", "", "must be positive");
  GoldenCase c;
  c.name = options.name.empty() ? fs::path(scenario_path).stem().string() : options.name;
  if (c.name.empty() || c.name.find_first_of("/\\") != std::string::npos || c.name[0] == '.')
    throw io::InputError("--name", "", "'" + c.name + "' cannot name a CSV file");
  c.kind = "scenario";
  c.scenario = fs::relative(fs::absolute(scenario_path), fs::absolute(directory)).generic_string();
  c.scenario_sha256 = scenarioInputsSha256(scenario_path);
  c.plant = options.plant;
  c.duration = options.duration > 0.0 ? std::min(options.duration, scenario.simulation.duration)
                                      : scenario.simulation.duration;
  c.rate = options.rate;
  c.tolerances = options.tolerances;
  c.description = fs::path(scenario_path).filename().string() + ", closed loop on the " + c.plant +
                  " plant, noise off, " + sci(c.duration) + " s at " + sci(c.rate) +
                  " Hz: tool position, object pose, h_e";
  return c;
}

GoldenTrajectory simulateGoldenCase(const GoldenCase& golden_case, const std::string& directory,
                                    double until) {
  if (golden_case.kind == "scenario") return simulateScenario(golden_case, directory, until);
  if (golden_case.kind == "smooth_input") return simulateSmoothInput(golden_case, until);
  throw io::InputError("golden case " + golden_case.name, "kind",
                       "unknown kind '" + golden_case.kind + "'");
}

GoldenSet readGoldenSet(const std::string& directory) {
  const std::string manifest_path = (fs::path(directory) / "manifest.json").string();
  if (!fs::is_regular_file(manifest_path))
    throw io::InputError(manifest_path, "",
                         "missing: not a golden directory (coop golden record SCENARIO --dir " +
                             directory + " creates one)");
  std::ifstream in(manifest_path);
  if (!in) throw io::InputError(manifest_path, "", "cannot be read");
  json manifest;
  try {
    manifest = json::parse(in);
  } catch (const json::exception& e) {
    std::string reason = e.what();
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    throw io::InputError(manifest_path, "json", reason);
  }
  try {
    if (!manifest.is_object() || manifest.value("format", std::string()) != kManifestFormat)
      throw io::InputError(manifest_path, "format",
                           std::string("is not \"") + kManifestFormat + "\"");
    const json& list = key(manifest, "cases", manifest_path);
    if (!list.is_array()) throw io::InputError(manifest_path, "cases", "must be a list");
    GoldenSet set;
    for (std::size_t k = 0; k < list.size(); ++k) {
      GoldenCase c = readCase(list[k], manifest_path, k);
      for (const GoldenCase& other : set.cases)
        if (other.name == c.name)
          throw io::InputError(manifest_path, "cases[" + std::to_string(k) + "].name",
                               "'" + c.name + "' appears twice");
      GoldenTrajectory g;
      g.name = c.name;
      const std::string at = "cases[" + std::to_string(k) + "].columns";
      for (const json& col : key(list[k], "columns", manifest_path)) {
        GoldenColumn column;
        column.name = text(col, "name", manifest_path, at + ".");
        column.unit = text(col, "unit", manifest_path, at + ".");
        try {
          column.group = goldenColumnGroup(column.unit);
        } catch (const std::invalid_argument& e) {
          throw io::InputError(manifest_path, at, e.what());
        }
        column.tolerance = c.tolerances.at(column.group);
        g.columns.push_back(column);
      }
      const std::string csv =
          (fs::path(directory) / text(list[k], "file", manifest_path, "cases[].")).string();
      g.rows = readCsvRows(csv, g.columns);
      const long rows =
          key(key(list[k], "sampling", manifest_path), "rows", manifest_path).get<long>();
      if (static_cast<long>(g.rows.size()) != rows)
        throw io::InputError(csv, "",
                             "has " + std::to_string(g.rows.size()) +
                                 " rows, the manifest records " + std::to_string(rows) +
                                 " (truncated?)");
      set.cases.push_back(std::move(c));
      set.trajectories.push_back(std::move(g));
    }
    return set;
  } catch (const json::exception& e) {
    throw io::InputError(manifest_path, "", std::string("malformed: ") + e.what());
  }
}

void writeGoldenSet(const std::string& directory, const GoldenSet& set) {
  fs::create_directories(directory);
  json manifest;
  manifest["format"] = kManifestFormat;
  manifest["what"] =
      "coop golden trajectories: each case's CSV and how it was made, compared by `coop golden "
      "check DIR`, re-recorded by `coop golden update DIR [--case NAME]`, added by `coop golden "
      "record SCENARIO --dir DIR`; scenario paths are relative to this file";
  manifest["tolerance"] = goldenToleranceRationale();
  json list = json::array();
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    const GoldenTrajectory& g = set.trajectories.at(i);
    list.push_back(caseJson(set.cases[i], g));
    writeFileAtomically((fs::path(directory) / (set.cases[i].name + ".csv")).string(),
                        csvText(g, set.cases[i]));
  }
  manifest["cases"] = list;
  writeFileAtomically((fs::path(directory) / "manifest.json").string(), manifest.dump(1) + "\n");
}

bool putGoldenCase(GoldenSet& set, const GoldenCase& golden_case,
                   const GoldenTrajectory& trajectory) {
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    if (set.cases[i].name != golden_case.name) continue;
    set.cases[i] = golden_case;
    set.trajectories[i] = trajectory;
    return true;
  }
  set.cases.push_back(golden_case);
  set.trajectories.push_back(trajectory);
  return false;
}

std::vector<GoldenColumnDifference> compareGoldenTrajectories(const GoldenTrajectory& stored,
                                                              const GoldenTrajectory& fresh) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<GoldenColumnDifference> out;
  for (const GoldenColumn& col : stored.columns)
    out.push_back({stored.name + ".csv", col.name, col.unit, 0.0, 0.0, col.tolerance, -1.0});
  bool columns_match = fresh.columns.size() == stored.columns.size();
  for (std::size_t i = 0; columns_match && i < stored.columns.size(); ++i)
    columns_match = fresh.columns[i].name == stored.columns[i].name;
  if (!columns_match || fresh.rows.empty()) {
    for (GoldenColumnDifference& d : out) d.max_difference = inf, d.first_above_time = 0.0;
    return out;
  }
  const double last_time = fresh.rows.back().front();
  std::size_t compared = 0;
  for (std::size_t k = 0; k < stored.rows.size(); ++k) {
    if (stored.rows[k].front() > last_time + 1e-9) break;
    ++compared;
    if (k >= fresh.rows.size()) {
      for (GoldenColumnDifference& d : out) d.max_difference = inf;
      break;
    }
    const double t = stored.rows[k].front();
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double diff = std::abs(stored.rows[k][i] - fresh.rows[k][i]);
      if (diff > out[i].max_difference || !std::isfinite(diff)) {
        out[i].max_difference = std::isfinite(diff) ? diff : inf;
        out[i].at_time = t;
      }
      if (out[i].first_above_time < 0.0 && !(diff <= out[i].tolerance)) out[i].first_above_time = t;
    }
  }
  if (compared != fresh.rows.size())  // fresh rows beyond the stored ones, or fewer stored
    for (GoldenColumnDifference& d : out) d.max_difference = inf;
  return out;
}

double GoldenCaseOutcome::worstFraction() const {
  double worst = 0.0;
  for (const GoldenColumnDifference& d : differences) {
    const double f =
        d.tolerance > 0.0 ? d.max_difference / d.tolerance : (d.max_difference > 0.0 ? 1e300 : 0.0);
    if (f > worst || !std::isfinite(f)) worst = std::isfinite(f) ? f : 1e300;
  }
  return worst;
}

std::string GoldenCaseOutcome::firstAbove() const {
  const GoldenColumnDifference* first = nullptr;
  for (const GoldenColumnDifference& d : differences)
    if (d.first_above_time >= 0.0 &&
        (first == nullptr || d.first_above_time < first->first_above_time))
      first = &d;
  return first == nullptr ? "" : first->column + " at t = " + sci(first->first_above_time) + " s";
}

GoldenCaseOutcome checkGoldenCase(const GoldenSet& set, std::size_t index,
                                  const std::string& directory, bool quick) {
  const GoldenCase& c = set.cases.at(index);
  GoldenCaseOutcome outcome;
  outcome.name = c.name;
  if (c.kind == "scenario") {
    const std::string path = (fs::path(directory) / c.scenario).lexically_normal().string();
    if (!fs::is_regular_file(path))
      throw io::InputError(path, "", "is not a file (the scenario of golden case " + c.name + ")");
    try {
      outcome.current_sha256 = scenarioInputsSha256(path);
    } catch (const io::InputError&) {  // it loaded when recorded: its inputs changed
      outcome.current_sha256 = io::sha256OfFile(path);
    }
    if (outcome.current_sha256 != c.scenario_sha256) {
      outcome.status = GoldenCaseOutcome::Status::ScenarioChanged;
      return outcome;
    }
  }
  const double until = quick && c.kind == "scenario" ? 4.0 : -1.0;
  const GoldenTrajectory fresh = simulateGoldenCase(c, directory, until);
  outcome.rows = static_cast<long>(fresh.rows.size());
  outcome.differences = compareGoldenTrajectories(set.trajectories.at(index), fresh);
  for (const GoldenColumnDifference& d : outcome.differences)
    if (!d.passed()) outcome.status = GoldenCaseOutcome::Status::Regression;
  return outcome;
}

CheckResult goldenOutcomeResult(const GoldenCaseOutcome& outcome, const GoldenCase& golden_case) {
  CheckResult r;
  r.name = "golden:" + outcome.name;
  r.title = "golden case " + outcome.name + ": " + golden_case.description;
  r.compared = "the case re-simulated now against its stored CSV, column by column";
  r.metric = "max over columns and rows of |now - stored| / column tolerance";
  r.unit = "fraction of tolerance";
  r.tolerance = 1.0;
  r.samples = outcome.rows;
  if (outcome.status == GoldenCaseOutcome::Status::ScenarioChanged) {
    r.changed_input = true;
    r.worst_error = 0.0;
    r.passed = false;
    r.notes.push_back("the scenario file changed since recording (sha256 " +
                      golden_case.scenario_sha256 + " then, " + outcome.current_sha256 +
                      " now): not compared; coop golden update DIR --case " + outcome.name +
                      " re-records it");
    return r;
  }
  r.worst_error = outcome.worstFraction();
  r.worst_at = outcome.firstAbove();
  for (const GoldenColumnDifference& d : outcome.differences)
    r.addRow(d.column, sci(d.max_difference) + " " + d.unit + " at t = " + sci(d.at_time) +
                           " s (tolerance " + sci(d.tolerance) + " " + d.unit + ")");
  r.judge();
  return r;
}

CheckResult checkGoldenRegression(const CheckContext& context) {
  return checkGoldenRegressionIn(defaultGoldenDirectory(), context.quick);
}

CheckResult checkGoldenRegressionIn(const std::string& directory, bool quick) {
  CheckResult r;
  r.name = "golden_regression";
  r.title = "Golden regression: the stored golden trajectories re-simulated";
  r.compared = "trajectories re-simulated now against the stored golden CSVs of " + directory +
               (quick ? " (quick: scenario cases up to 4 s)" : "");
  r.metric = "max over files, columns and rows of |now - stored| / column tolerance";
  r.unit = "fraction of tolerance";
  r.tolerance = 1.0;
  const GoldenSet set = readGoldenSet(directory);
  r.addRow("tolerance", goldenToleranceRationale());
  detail::Worst worst;
  std::string changed;  // cases whose scenario file changed since recording
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    const GoldenCaseOutcome outcome = checkGoldenCase(set, i, directory, quick);
    r.samples += outcome.rows;
    if (outcome.status == GoldenCaseOutcome::Status::ScenarioChanged) {
      changed += (changed.empty() ? "" : ", ") + set.cases[i].name;
      r.addRow(set.cases[i].name, "scenario file changed since recording: not compared");
      continue;
    }
    const double fraction = outcome.worstFraction();
    const std::string first = outcome.firstAbove();
    worst.update(fraction, set.cases[i].name + (first.empty() ? "" : ", first above: " + first));
    r.addRow(set.cases[i].name + " (" + std::to_string(outcome.rows) + " rows, revision " +
                 set.cases[i].revision + ")",
             "worst " + sci(fraction) + " of tolerance" +
                 (first.empty() ? "" : ", first above tolerance: " + first));
  }
  r.worst_error = worst.value;
  r.worst_at = worst.where;
  r.judge();
  if (!changed.empty()) {  // a changed input is reported as such, never as a number
    r.changed_input = true;
    r.passed = false;
    r.notes.push_back("scenario file changed since recording, not compared: " + changed +
                      " (coop golden update DIR --case NAME re-records a case)");
  }
  return r;
}

}  // namespace coop::verification
