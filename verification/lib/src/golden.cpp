// Golden-trajectory regression (golden.hpp): generation of the cases, simulation on the
// reference plant (sim::makePlant; the paper's case through sim::runClosedLoop), the CSV and
// manifest files, and the comparison.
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
#include "coop/sim/output.hpp"
#include "coop/sim/plant.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/sim/simulation.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/report.hpp"
#include "random_system.hpp"
#include "reference_systems.hpp"

#ifndef COOP_SOURCE_DIR
#define COOP_SOURCE_DIR "."
#endif

namespace coop::verification {

namespace fs = std::filesystem;
using sim::writeFileAtomically;
using json = nlohmann::ordered_json;
using detail::sci;

double goldenTolerance(const std::string& unit) {
  if (unit == "s") return 1e-12;  // the sample times themselves
  if (unit == "m" || unit == "1") return 1e-9;
  if (unit == "m/s" || unit == "rad/s") return 1e-8;
  if (unit == "N" || unit == "N m") return 1e-6;
  throw std::invalid_argument("no golden tolerance for the unit '" + unit + "'");
}

std::string goldenToleranceRationale() {
  return "absolute, per unit: 1e-9 m and 1e-9 on quaternion components, 1e-8 m/s and rad/s, "
         "1e-6 N and N m. The reference plant is deterministic on one machine and build, but a "
         "compiler or flag change perturbs rounding (1e-16) and with it the error-controlled "
         "integrator's step sequence (accuracy 1e-10): the trajectories then differ by the "
         "integration error, not by the rounding. The tolerances sit about 100x above the "
         "integration error (the reference against itself at a 100x tighter accuracy, and the "
         "independent reduced plant against the reference, differ by ~1e-11 m) and far below a "
         "change of the physics.";
}

std::string defaultGoldenDirectory() {
  return std::string(COOP_SOURCE_DIR) + "/fixtures/golden";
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

/// Quaternion as [w, x, y, z] (DESIGN §2: scalar first in files).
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

std::vector<GoldenColumn> columns(const std::vector<std::pair<std::string, std::string>>& spec) {
  std::vector<GoldenColumn> c;
  for (const auto& [name, unit] : spec) c.push_back({name, unit, goldenTolerance(unit)});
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
  const double duration = key(d, "duration", where).get<double>();
  const double rate = key(d, "sample_rate", where).get<double>();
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
  g.columns = columns(stateColumns());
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
// The paper's case: the closed loop on the reference plant through sim::runClosedLoop.

GoldenTrajectory simulatePaperClosedLoop(const GoldenCase& c, double until) {
  const std::string where = "golden case " + c.name;
  const json& d = c.definition;
  const std::string scenario_path =
      std::string(COOP_SOURCE_DIR) + "/" + key(d, "scenario", where).get<std::string>();
  const sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(scenario_path);
  const double duration = key(d, "duration", where).get<double>();
  const double rate = key(d, "sample_rate", where).get<double>();
  const long stride = std::lround(scenario.simulation.output_rate / rate);
  if (stride < 1 || std::abs(stride * rate - scenario.simulation.output_rate) > 1e-9)
    throw io::InputError(where, "sample_rate", "must divide the scenario's output rate");
  auto plant = sim::makePlant(sim::PlantKind::Reference, scenario.model,
                              scenario.simulation.reduced, scenario.simulation.reference);
  sim::RunOptions options;
  options.duration = until < 0.0 ? duration : std::min(until, duration);
  options.noise = false;
  const sim::RunResult result = sim::runClosedLoop(scenario, *plant, options);
  if (!result.complete)
    throw std::runtime_error(where + ": the reference run stopped: " + result.failure);
  GoldenTrajectory g;
  g.name = c.name;
  g.columns = columns({{"t", "s"},
                       {"tool_x", "m"},
                       {"tool_y", "m"},
                       {"tool_z", "m"},
                       {"object_x", "m"},
                       {"object_y", "m"},
                       {"object_z", "m"},
                       {"q_w", "1"},
                       {"q_x", "1"},
                       {"q_y", "1"},
                       {"q_z", "1"},
                       {"h_e_fx", "N"},
                       {"h_e_fy", "N"},
                       {"h_e_fz", "N"},
                       {"h_e_tx", "N m"},
                       {"h_e_ty", "N m"},
                       {"h_e_tz", "N m"}});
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
  std::ifstream in(path);
  if (!in) throw io::InputError(path, "file", "cannot be read (coop golden --update writes it)");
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
                               std::to_string(columns.size()));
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

}  // namespace

std::vector<GoldenCase> generateGoldenCases() {
  std::vector<GoldenCase> cases;
  {
    GoldenCase c;
    c.name = "paper_reference_20s";
    c.description =
        "the paper's scenario (fixtures/paper_peeling.yaml), closed loop on the reference plant, "
        "noise off, the first 20 s, sampled at 10 Hz: tool position, object pose, h_e";
    c.definition = json{{"kind", "paper_closed_loop"},
                        {"scenario", "fixtures/paper_peeling.yaml"},
                        {"duration", 20.0},
                        {"sample_rate", 10.0}};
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
    c.description = "random anisotropic system with N = " + std::to_string(n) +
                    " arms and random grasps (seed " + std::to_string(7000 + n) +
                    "), reference plant, smooth sinusoidal x_o^d and constant h_i^d, 2 s at 50 Hz: "
                    "object pose and twist";
    c.definition =
        json{{"kind", "smooth_input"},
             {"seed", 7000 + n},
             {"duration", 2.0},
             {"sample_rate", 50.0},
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

GoldenTrajectory simulateGoldenCase(const GoldenCase& golden_case, double until) {
  const std::string kind =
      key(golden_case.definition, "kind", "golden case " + golden_case.name).get<std::string>();
  if (kind == "paper_closed_loop") return simulatePaperClosedLoop(golden_case, until);
  if (kind == "smooth_input") return simulateSmoothInput(golden_case, until);
  throw io::InputError("golden case " + golden_case.name, "kind", "unknown kind '" + kind + "'");
}

GoldenSet readGoldenSet(const std::string& directory) {
  const std::string manifest_path = (fs::path(directory) / "manifest.json").string();
  std::ifstream in(manifest_path);
  if (!in)
    throw io::InputError(manifest_path, "file",
                         "cannot be read (run coop golden --update to create the golden set)");
  GoldenSet set;
  try {
    set.manifest = json::parse(in);
  } catch (const json::exception& e) {
    throw io::InputError(manifest_path, "json", e.what());
  }
  const json& files = key(set.manifest, "cases", manifest_path);
  for (const json& f : files) {
    GoldenCase c;
    c.name = key(f, "name", manifest_path).get<std::string>();
    c.description = key(f, "description", manifest_path).get<std::string>();
    c.definition = key(f, "definition", manifest_path);
    GoldenTrajectory g;
    g.name = c.name;
    for (const json& col : key(f, "columns", manifest_path))
      g.columns.push_back({key(col, "name", manifest_path).get<std::string>(),
                           key(col, "unit", manifest_path).get<std::string>(),
                           key(col, "tolerance", manifest_path).get<double>()});
    g.rows = readCsvRows(
        (fs::path(directory) / key(f, "file", manifest_path).get<std::string>()).string(),
        g.columns);
    set.cases.push_back(std::move(c));
    set.trajectories.push_back(std::move(g));
  }
  return set;
}

void writeGoldenSet(const std::string& directory, const std::vector<GoldenCase>& cases,
                    const std::vector<GoldenTrajectory>& trajectories, const std::string& command,
                    const std::string& revision, const std::string& date) {
  fs::create_directories(directory);
  json manifest;
  manifest["what"] =
      "coop golden trajectories (issue 5): reference-plant (Simbody) runs, compared by "
      "`coop golden`, `coop verify` (golden_regression) and CTest (golden_compare)";
  manifest["command"] = command;
  manifest["revision"] = revision;
  manifest["date"] = date;
  manifest["tolerance"] = goldenToleranceRationale();
  json list = json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const GoldenTrajectory& g = trajectories.at(i);
    json cols = json::array();
    for (const GoldenColumn& c : g.columns)
      cols.push_back(json{{"name", c.name}, {"unit", c.unit}, {"tolerance", c.tolerance}});
    list.push_back(json{{"name", cases[i].name},
                        {"file", cases[i].name + ".csv"},
                        {"description", cases[i].description},
                        {"rows", g.rows.size()},
                        {"columns", cols},
                        {"definition", cases[i].definition}});
    writeFileAtomically((fs::path(directory) / (cases[i].name + ".csv")).string(),
                        csvText(g, cases[i]));
  }
  manifest["cases"] = list;
  writeFileAtomically((fs::path(directory) / "manifest.json").string(), manifest.dump(1) + "\n");
}

std::vector<GoldenColumnDifference> compareGoldenTrajectories(const GoldenTrajectory& stored,
                                                              const GoldenTrajectory& fresh) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<GoldenColumnDifference> out;
  for (const GoldenColumn& col : stored.columns)
    out.push_back({stored.name + ".csv", col.name, 0.0, 0.0, col.tolerance});
  bool columns_match = fresh.columns.size() == stored.columns.size();
  for (std::size_t i = 0; columns_match && i < stored.columns.size(); ++i)
    columns_match = fresh.columns[i].name == stored.columns[i].name;
  if (!columns_match || fresh.rows.empty()) {
    for (GoldenColumnDifference& d : out) d.max_difference = inf;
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
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double diff = std::abs(stored.rows[k][i] - fresh.rows[k][i]);
      if (diff > out[i].max_difference || !std::isfinite(diff)) {
        out[i].max_difference = std::isfinite(diff) ? diff : inf;
        out[i].at_time = stored.rows[k].front();
      }
    }
  }
  if (compared != fresh.rows.size())  // fresh rows beyond the stored ones, or fewer stored
    for (GoldenColumnDifference& d : out) d.max_difference = inf;
  return out;
}

CheckResult checkGoldenRegression(const CheckContext& context) {
  return checkGoldenRegressionIn(defaultGoldenDirectory(), context.quick);
}

CheckResult checkGoldenRegressionIn(const std::string& directory, bool quick) {
  CheckResult r;
  r.name = "golden_regression";
  r.title = "Golden regression: the reference plant against fixtures/golden";
  r.compared =
      "reference-plant (Simbody) trajectories re-simulated now against the stored "
      "golden CSVs of " +
      directory + (quick ? " (quick: the paper's case up to 4 s)" : "");
  r.metric = "max over files, columns and rows of |now - stored| / column tolerance";
  r.tolerance = 1.0;
  const GoldenSet set = readGoldenSet(directory);
  r.addRow("golden revision / date", set.manifest.value("revision", std::string("?")) + " / " +
                                         set.manifest.value("date", std::string("?")));
  r.addRow("tolerance", goldenToleranceRationale());
  detail::Worst worst;
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    const bool paper = set.cases[i].definition.value("kind", std::string()) == "paper_closed_loop";
    const double until = quick && paper ? 4.0 : -1.0;
    const GoldenTrajectory fresh = simulateGoldenCase(set.cases[i], until);
    r.samples += static_cast<long>(fresh.rows.size());
    double case_worst = 0.0;
    std::string case_worst_column;
    for (const GoldenColumnDifference& d : compareGoldenTrajectories(set.trajectories[i], fresh)) {
      const double fraction = d.max_difference / d.tolerance;
      worst.update(fraction, d.file + " column " + d.column + " at t = " + sci(d.at_time) + " s");
      if (fraction > case_worst || !std::isfinite(fraction)) {
        case_worst = fraction;
        case_worst_column =
            d.column + " " + sci(d.max_difference) + " (tolerance " + sci(d.tolerance) + ")";
      }
    }
    r.addRow(set.cases[i].name + " (" + std::to_string(fresh.rows.size()) + " rows)",
             "worst " + sci(case_worst) + " of tolerance" +
                 (case_worst_column.empty() ? "" : ": " + case_worst_column));
  }
  r.worst_error = worst.value;
  r.worst_at = worst.where;
  r.judge();
  return r;
}

}  // namespace coop::verification
