#include "coop/study/sweep.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>

#include "coop/io/scenario.hpp"
#include "coop/io/sha256.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/study/summary_path.hpp"

namespace coop::study {

using io::InputError;
using io::YamlValue;

std::string formatNumber(double x) {
  char buffer[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, x == 0.0 ? 0.0 : x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

std::vector<KeyStep> parseKeyPath(const std::string& path) {
  std::vector<KeyStep> steps;
  std::size_t at = 0;
  const auto nameChar = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  while (at < path.size()) {
    if (path[at] == '[') {
      const std::size_t close = path.find(']', at);
      if (close == std::string::npos || close == at + 1) return {};
      const std::string digits = path.substr(at + 1, close - at - 1);
      for (char c : digits)
        if (!std::isdigit(static_cast<unsigned char>(c))) return {};
      if (digits.size() > 9) return {};
      steps.push_back({"", static_cast<std::size_t>(std::stoul(digits))});
      at = close + 1;
    } else {
      if (!steps.empty()) {
        if (path[at] != '.') return {};
        ++at;
      }
      const std::size_t start = at;
      while (at < path.size() && nameChar(path[at])) ++at;
      if (at == start) return {};
      steps.push_back({path.substr(start, at - start), 0});
    }
    if (at < path.size() && path[at] != '.' && path[at] != '[') return {};
  }
  return steps;
}

namespace {

std::string describeStep(const std::vector<KeyStep>& path, std::size_t upto) {
  std::string text;
  for (std::size_t i = 0; i < upto; ++i)
    text += path[i].name.empty() ? "[" + std::to_string(path[i].index) + "]"
                                 : (text.empty() ? "" : ".") + path[i].name;
  return text;
}

/// The node at `path` below `root`, or an empty optional and `why` when it is not there.
std::optional<YAML::Node> findNode(const YAML::Node& root, const std::vector<KeyStep>& path,
                                   std::string& why) {
  YAML::Node node = root;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string where = i == 0 ? "the document" : "'" + describeStep(path, i) + "'";
    const KeyStep& step = path[i];
    if (!step.name.empty()) {
      if (!node.IsMap()) {
        why = where + " is not a map";
        return std::nullopt;
      }
      const YAML::Node& map = node;
      YAML::Node child = map[step.name];
      if (!child) {
        std::string known;
        for (auto it = map.begin(); it != map.end(); ++it)
          known += (known.empty() ? "" : ", ") + it->first.Scalar();
        why = "'" + step.name + "' is not in " + where + " (there: " + known + ")";
        return std::nullopt;
      }
      node.reset(child);
    } else {
      if (!node.IsSequence()) {
        why = where + " is not a list";
        return std::nullopt;
      }
      if (step.index >= node.size()) {
        why = where + " has " + std::to_string(node.size()) + " entries";
        return std::nullopt;
      }
      const YAML::Node& list = node;
      YAML::Node child = list[step.index];
      node.reset(child);
    }
  }
  return node;
}

/// Replaces the node at `path` (which exists) below `root` by `value`.
void replaceNode(YAML::Node root, const std::vector<KeyStep>& path, const YAML::Node& value) {
  std::string why;
  std::vector<KeyStep> parent_path(path.begin(), path.end() - 1);
  YAML::Node parent = *findNode(root, parent_path, why);
  const KeyStep& last = path.back();
  if (last.name.empty())
    parent[last.index] = value;
  else
    parent[last.name] = value;
}

bool readNumber(const YAML::Node& node, double& x) {
  return node.IsScalar() && YAML::convert<double>::decode(node, x) && std::isfinite(x);
}

/// The numbers of a number or (nested) list of numbers, in order; false if anything else.
bool leafNumbers(const YAML::Node& node, std::vector<double>& out) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      if (!leafNumbers(node[i], out)) return false;
    return node.size() > 0;
  }
  double x = 0.0;
  if (!readNumber(node, x)) return false;
  out.push_back(x);
  return true;
}

/// `shape` with its numbers replaced, in order, by `x` (from `at` on).
YAML::Node withNumbers(const YAML::Node& shape, const std::vector<double>& x, std::size_t& at) {
  if (!shape.IsSequence()) return YAML::Node(formatNumber(x[at++]));
  YAML::Node list(YAML::NodeType::Sequence);
  list.SetStyle(YAML::EmitterStyle::Flow);
  for (std::size_t i = 0; i < shape.size(); ++i) list.push_back(withNumbers(shape[i], x, at));
  return list;
}

YAML::Node numberList(const std::vector<double>& x) {
  if (x.size() == 1) return YAML::Node(formatNumber(x[0]));
  YAML::Node list(YAML::NodeType::Sequence);
  list.SetStyle(YAML::EmitterStyle::Flow);
  for (double v : x) list.push_back(formatNumber(v));
  return list;
}

// ---------------------------------------------------------------------------------------
// Random draws: SplitMix64 (fully specified, the same numbers on every platform) seeded from
// the sweep's seed, the run's index and the axis, so each run's draws are its own.

std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

class RunRandom {
 public:
  RunRandom(std::uint64_t seed, std::uint64_t run, std::uint64_t axis) {
    std::uint64_t s = seed;
    state_ = splitMix64(s) ^ (run * 0xd1342543de82ef95ull);
    s = state_;
    state_ = splitMix64(s) ^ (axis * 0xaf251af3b0f025b5ull);
    splitMix64(state_);
  }
  /// Uniform in (0, 1).
  double open01() { return (static_cast<double>(splitMix64(state_) >> 11) + 0.5) * 0x1.0p-53; }
  /// Standard normal (Box-Muller).
  double normal() {
    const double u1 = open01(), u2 = open01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  std::uint64_t state_ = 0;
};

double draw(const Axis& axis, RunRandom& random) {
  switch (axis.distribution) {
    case Distribution::Uniform:
      return axis.a + (axis.b - axis.a) * random.open01();
    case Distribution::Normal:
      return axis.a + axis.b * random.normal();
    case Distribution::LogUniform:
      return std::exp(std::log(axis.a) + (std::log(axis.b) - std::log(axis.a)) * random.open01());
    case Distribution::None:
      break;
  }
  return 0.0;
}

// ---------------------------------------------------------------------------------------
// Reading the sweep file

const std::vector<std::string> kAxisForms = {"values",  "log_grid", "range",
                                             "uniform", "normal",   "log_uniform"};

std::vector<KeyStep> readKeyPath(const YamlValue& value) {
  const std::string text = io::readString(value);
  std::vector<KeyStep> path = parseKeyPath(text);
  if (path.empty() || !path.front().name.size())
    value.fail("'" + text +
               "' is not a key path (expected e.g. object.mass or arms[0].grasp.position)");
  return path;
}

YAML::Node targetNode(const Sweep& sweep, const YamlValue& key, const std::vector<KeyStep>& path) {
  std::string why;
  const std::optional<YAML::Node> node = findNode(sweep.base.node(), path, why);
  if (!node)
    key.fail("the base scenario " + sweep.base_path + " has no key '" + io::readString(key) +
             "': " + why);
  return *node;
}

void readGrid(const YamlValue& entry, const std::string& form, Axis& axis) {
  const YamlValue spec = entry.at(form);
  if (form == "values") {
    spec.requireSequence();
    if (spec.size() == 0) spec.fail("empty grid: give at least one value");
    for (std::size_t i = 0; i < spec.size(); ++i)
      axis.values.push_back(YAML::Clone(spec.at(i).node()));
  } else if (form == "log_grid") {
    spec.refuseUnknownKeys({"from", "to", "count"});
    const double from = io::readPositiveScalar(spec.at("from"));
    const double to = io::readPositiveScalar(spec.at("to"));
    const long long count = io::readInteger(spec.at("count"));
    if (count < 1) spec.at("count").fail("empty grid: count must be >= 1");
    if (count == 1 && from != to)
      spec.at("count").fail("a grid from 'from' to 'to' needs count >= 2");
    for (long long k = 0; k < count; ++k) {
      const double x =
          count == 1 ? from
                     : std::exp(std::log(from) + (std::log(to) - std::log(from)) *
                                                     static_cast<double>(k) / double(count - 1));
      axis.values.push_back(YAML::Node(formatNumber(k == count - 1 ? to : (k == 0 ? from : x))));
    }
    axis.logarithmic = true;
  } else {  // range
    spec.refuseUnknownKeys({"from", "to", "step"});
    const long long from = io::readInteger(spec.at("from"));
    const long long to = io::readInteger(spec.at("to"));
    const long long step = io::readOptional(spec, "step", 1LL, io::readInteger);
    if (step <= 0) spec.at("step").fail("must be >= 1");
    if (to < from) spec.at("to").fail("empty grid: 'to' is below 'from'");
    if ((to - from) / step >= 10000000) spec.fail("more than 10^7 values");
    for (long long v = from; v <= to; v += step)
      axis.values.push_back(YAML::Node(std::to_string(v)));
  }
}

void readDistribution(const YamlValue& entry, const std::string& form, Axis& axis) {
  const YamlValue spec = entry.at(form);
  if (form == "normal") {
    spec.refuseUnknownKeys({"mean", "sd"});
    axis.distribution = Distribution::Normal;
    axis.a = io::readScalar(spec.at("mean"));
    axis.b = io::readScalar(spec.at("sd"));
    if (!(axis.b > 0.0))
      spec.at("sd").fail("invalid distribution: the standard deviation must be > 0");
    return;
  }
  spec.refuseUnknownKeys({"low", "high"});
  axis.distribution = form == "uniform" ? Distribution::Uniform : Distribution::LogUniform;
  axis.a = io::readScalar(spec.at("low"));
  axis.b = io::readScalar(spec.at("high"));
  if (!(axis.a < axis.b)) spec.at("high").fail("invalid distribution: 'high' must be above 'low'");
  if (axis.distribution == Distribution::LogUniform) {
    if (!(axis.a > 0.0)) spec.at("low").fail("invalid distribution: log_uniform needs 'low' > 0");
    axis.logarithmic = true;
  }
}

Axis readAxis(const Sweep& sweep, const YamlValue& entry) {
  std::vector<std::string> known = {"key", "change"};
  known.insert(known.end(), kAxisForms.begin(), kAxisForms.end());
  entry.refuseUnknownKeys(known);
  Axis axis;
  const YamlValue key = entry.at("key");
  axis.path = readKeyPath(key);
  axis.key = io::readString(key);
  const YAML::Node target = targetNode(sweep, key, axis.path);
  std::vector<double> base_numbers;
  const bool numeric_target = leafNumbers(target, base_numbers);
  axis.components = numeric_target ? base_numbers.size() : 1;
  axis.change = io::readOptional(entry, "change", Change::Set, [](const YamlValue& v) {
    return io::readEnum<Change>(
        v, {{"set", Change::Set}, {"add", Change::Add}, {"relative", Change::Relative}});
  });

  std::string form;
  for (const std::string& f : kAxisForms) {
    if (!entry.has(f)) continue;
    if (!form.empty())
      entry.fail("give one of values, log_grid, range, uniform, normal, log_uniform, not both '" +
                 form + "' and '" + f + "'");
    form = f;
  }
  if (form.empty())
    entry.fail("missing the values: give values, log_grid, range, uniform, normal or log_uniform");
  const bool random = form == "uniform" || form == "normal" || form == "log_uniform";
  if (random)
    readDistribution(entry, form, axis);
  else
    readGrid(entry, form, axis);

  // Numbers: a grid value is one number (for every component) or one per component.
  const YamlValue spec = entry.at(form);
  bool numeric_values = true;
  for (std::size_t i = 0; i < axis.values.size(); ++i) {
    std::vector<double> x;
    if (!leafNumbers(axis.values[i], x)) {
      numeric_values = false;
      continue;
    }
    if (numeric_target && x.size() != 1 && x.size() != axis.components)
      spec.at(i).fail("expected one number or " + std::to_string(axis.components) +
                      " (the numbers at " + axis.key + "), got " + std::to_string(x.size()));
  }
  axis.numeric = numeric_target && numeric_values;
  if (!axis.numeric && (random || axis.change != Change::Set))
    key.fail(std::string(random ? "a random draw" : "change 'add'/'relative'") +
             " needs a number or a list of numbers at the key (the base has " +
             io::describeYamlNode(target) + ")");
  return axis;
}

sim::PlantKind readPlant(const YamlValue& v) {
  return io::readEnum<sim::PlantKind>(
      v, {{"reduced", sim::PlantKind::Reduced}, {"reference", sim::PlantKind::Reference}});
}

std::vector<std::string> readMetricList(const YamlValue& list,
                                        const nlohmann::ordered_json& skeleton, bool booleans) {
  list.requireSequence();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlValue entry = list.at(i);
    const std::string name = io::readString(entry);
    if (parseKeyPath(name).empty()) entry.fail("'" + name + "' is not a summary.json key path");
    const nlohmann::ordered_json* found = findInSummary(skeleton, name);
    if (!found)
      entry.fail("summary.json has no entry '" + name +
                 "' (e.g. rms.y_error_m, acceptance.passed, acceptance.checks.path_z_step.value)");
    if (booleans && !found->is_boolean()) entry.fail("'" + name + "' is not a true/false entry");
    if (std::find(names.begin(), names.end(), name) != names.end()) entry.fail("given twice");
    names.push_back(name);
  }
  return names;
}

}  // namespace

namespace {

/// Whether a scenario document's task is a `trajectory` task.
/// (yaml-cpp: a missing key gives an invalid node, on which only IsDefined() may be called.)
bool isTrajectoryTask(const YAML::Node& document) {
  if (!document.IsDefined() || !document.IsMap()) return false;
  const YAML::Node task = document["task"];
  if (!task.IsDefined() || !task.IsMap()) return false;
  const YAML::Node type = task["type"];
  return type.IsDefined() && type.IsScalar() && type.Scalar() == "trajectory";
}

/// A trajectory task's `task.file` as written (empty when it is missing or not a string).
std::string taskFileName(const YAML::Node& document) {
  const YAML::Node file = document["task"]["file"];
  return file.IsDefined() && file.IsScalar() ? file.Scalar() : "";
}

/// `document` (a trajectory task) reading `file`.
YAML::Node withTaskFile(const YAML::Node& document, const std::string& file) {
  YAML::Node copy = YAML::Clone(document);
  copy["task"]["file"] = file;
  return copy;
}

}  // namespace

Sweep loadSweep(const std::string& path, const std::string& base_override, bool check_runs,
                const std::string& trajectory_override) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw InputError(path, "", "cannot read: is a directory, not a file");
  Sweep sweep;  // (its base is a null node: assigning to it rebinds, rewrites nothing)
  sweep.path = path;
  sweep.text = io::readInputFile(path);
  sweep.sha256 = io::sha256Hex(sweep.text);
  const YamlValue root = io::parseYamlText(sweep.text, path);
  root.refuseUnknownKeys({"base", "plant", "duration", "seed", "samples", "trajectory", "set",
                          "axes", "metrics", "success"});

  const YamlValue base = root.at("base");
  if (base_override.empty()) {
    const fs::path given = io::readString(base);
    sweep.base_path = given.is_absolute()
                          ? given.string()
                          : (fs::path(path).parent_path() / given).lexically_normal().string();
  } else {
    sweep.base_path = base_override;
  }
  try {
    sweep.base_text = io::readInputFile(sweep.base_path);
    sweep.base = io::parseYamlText(sweep.base_text, sweep.base_path);
  } catch (const InputError& e) {
    base.fail("the base scenario cannot be used: " + std::string(e.what()));
  }
  sweep.base_sha256 = io::sha256Hex(sweep.base_text);
  sim::ClosedLoopScenario scenario;
  if (isTrajectoryTask(sweep.base.node())) {
    sweep.trajectory_name = taskFileName(sweep.base.node());
    if (!sweep.trajectory_name.empty())
      sweep.trajectory_file =
          trajectory_override.empty()
              ? sim::scenarioRelativePath(sweep.trajectory_name, sweep.base_path)
              : trajectory_override;
  }
  try {
    scenario = sim::readClosedLoopScenario(
        io::readScenario(sweep.trajectory_file.empty()
                             ? sweep.base
                             : YamlValue(withTaskFile(sweep.base.node(), sweep.trajectory_file),
                                         sweep.base_path, "")));
  } catch (const InputError& e) {
    base.fail("the base scenario cannot be used: " + std::string(e.what()));
  }

  if (const auto plant = root.find("plant")) sweep.plant = readPlant(*plant);
  sweep.duration = io::readOptional(root, "duration", 0.0, io::readPositiveScalar);
  const long long seed = io::readOptional(root, "seed", 1LL, io::readInteger);
  if (seed < 0) root.at("seed").fail("must be >= 0");
  sweep.seed = static_cast<std::uint64_t>(seed);
  const long long samples = io::readOptional(root, "samples", 1LL, io::readInteger);
  if (samples < 1) root.at("samples").fail("must be >= 1");
  sweep.samples = static_cast<std::size_t>(samples);
  sweep.trajectory = io::readOptional(root, "trajectory", false, io::readBool);

  if (const auto set = root.find("set")) {
    set->requireMap();
    for (auto it = set->node().begin(); it != set->node().end(); ++it) {
      const std::string key = it->first.Scalar();
      const YamlValue entry = set->at(key);
      const YamlValue key_value(it->first, path, entry.key());
      FixedChange change{key, readKeyPath(key_value), YAML::Clone(it->second)};
      targetNode(sweep, key_value, change.path);
      sweep.fixed.push_back(std::move(change));
    }
  }

  if (const auto axes = root.find("axes")) {
    axes->requireSequence();
    std::set<std::string> keys;
    for (std::size_t i = 0; i < axes->size(); ++i) {
      Axis axis = readAxis(sweep, axes->at(i));
      if (!keys.insert(axis.key).second) axes->at(i).at("key").fail("this key is swept twice");
      for (const FixedChange& f : sweep.fixed)
        if (f.key == axis.key) axes->at(i).at("key").fail("this key is also in 'set'");
      if (axis.distribution == Distribution::None) {
        if (sweep.grid_points > 100000000 / axis.values.size())
          axes->at(i).fail("more than 10^8 runs");
        sweep.grid_points *= axis.values.size();
      }
      sweep.axes.push_back(std::move(axis));
    }
  }
  if (sweep.runCount() > 100000000) root.at("samples").fail("more than 10^8 runs");

  // The summary.json entries a run has, from an empty result of the base scenario.
  sim::RunResult empty;
  const nlohmann::ordered_json skeleton = sim::summaryJson(scenario, empty, {path}, {}, "");
  if (const auto metrics = root.find("metrics"))
    sweep.metrics = readMetricList(*metrics, skeleton, false);
  if (const auto success = root.find("success"))
    sweep.success = readMetricList(*success, skeleton, true);
  else
    sweep.success = {"acceptance.passed"};

  if (check_runs) {
    for (std::size_t index = 0; index < sweep.runCount(); ++index) {
      const RunSpec run = deriveRun(sweep, index);
      try {
        sim::readClosedLoopScenario(io::readScenario(YamlValue(run.document, path, "")));
      } catch (const InputError& e) {
        throw InputError(path, "run " + std::to_string(index) + ": " + e.key(),
                         e.reason() + " (the derived scenario is invalid)");
      }
    }
  }
  return sweep;
}

RunSpec deriveRun(const Sweep& sweep, std::size_t index) {
  RunSpec run;
  run.index = index;
  run.document = YAML::Clone(sweep.base.node());
  for (const FixedChange& f : sweep.fixed) replaceNode(run.document, f.path, YAML::Clone(f.value));

  // Grid coordinates: the last grid axis varies fastest, then the random samples.
  std::size_t point = index / sweep.samples;
  std::vector<std::size_t> grid_index(sweep.axes.size(), 0);
  for (std::size_t a = sweep.axes.size(); a-- > 0;) {
    const Axis& axis = sweep.axes[a];
    if (axis.distribution != Distribution::None) continue;
    grid_index[a] = point % axis.values.size();
    point /= axis.values.size();
  }

  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const Axis& axis = sweep.axes[a];
    std::string why;
    const YAML::Node target = *findNode(run.document, axis.path, why);
    if (!axis.numeric) {  // set to the given node
      run.parameters.push_back(axis.values[grid_index[a]]);
      replaceNode(run.document, axis.path, YAML::Clone(axis.values[grid_index[a]]));
      continue;
    }
    std::vector<double> parameter;
    if (axis.distribution == Distribution::None) {
      leafNumbers(axis.values[grid_index[a]], parameter);
      run.parameters.push_back(axis.values[grid_index[a]]);
    } else {
      RunRandom random(sweep.seed, index, a);
      for (std::size_t c = 0; c < axis.components; ++c) parameter.push_back(draw(axis, random));
      run.parameters.push_back(numberList(parameter));
    }
    std::vector<double> x;
    leafNumbers(target, x);
    for (std::size_t c = 0; c < x.size(); ++c) {
      const double p = parameter.size() == 1 ? parameter[0] : parameter[c];
      x[c] = axis.change == Change::Set ? p : axis.change == Change::Add ? x[c] + p : x[c] * p;
    }
    std::size_t at = 0;
    replaceNode(run.document, axis.path, withNumbers(target, x, at));
  }
  YAML::Emitter out;
  out << run.document;
  run.text = std::string(out.c_str()) + "\n";
  const bool trajectory = isTrajectoryTask(run.document);
  if (trajectory &&
      (sweep.trajectory_file.empty() || taskFileName(run.document) != sweep.trajectory_name))
    throw InputError(sweep.path, "run " + std::to_string(index) + ": task.file",
                     "a sweep's trajectory runs read the base scenario's own CSV (task.file '" +
                         sweep.trajectory_name + "'); it cannot be set or swept");
  run.sha256 = sim::scenarioInputsSha256(run.text, trajectory ? sweep.trajectory_file : "");
  if (trajectory) run.document["task"]["file"] = sweep.trajectory_file;  // (run's own clone)
  return run;
}

std::vector<std::string> parameterColumns(const Sweep& sweep) {
  std::vector<std::string> columns;
  for (const Axis& axis : sweep.axes) {
    if (axis.distribution != Distribution::None && axis.components > 1) {
      for (std::size_t c = 0; c < axis.components; ++c)
        columns.push_back(axis.key + "[" + std::to_string(c) + "]");
    } else {
      columns.push_back(axis.key);
    }
  }
  return columns;
}

std::vector<std::string> parameterCells(const Sweep& sweep, const RunSpec& run) {
  std::vector<std::string> cells;
  for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
    const Axis& axis = sweep.axes[a];
    const YAML::Node& p = run.parameters[a];
    if (axis.distribution != Distribution::None && axis.components > 1) {
      for (std::size_t c = 0; c < axis.components; ++c) cells.push_back(p[c].Scalar());
    } else if (p.IsScalar()) {
      cells.push_back(p.Scalar());
    } else {
      YAML::Emitter out;
      out.SetSeqFormat(YAML::Flow);
      out.SetMapFormat(YAML::Flow);
      out << p;
      cells.push_back(out.c_str());
    }
  }
  return cells;
}

}  // namespace coop::study
