#include "coop/study/run_directory.hpp"

#include <atomic>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "coop/io/scenario.hpp"
#include "coop/io/sha256.hpp"
#include "coop/io/yaml_read.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/study/summary_path.hpp"

namespace coop::study {

namespace fs = std::filesystem;
using io::InputError;

namespace {

constexpr const char* kPlanFile = "plan.tsv";
constexpr const char* kSweepCopy = "sweep.yaml";
constexpr const char* kBaseCopy = "base.yaml";
constexpr const char* kTrajectoryCopy = "base_trajectory.csv";  ///< a trajectory base's CSV
constexpr const char* kPlanTag = "# coop sweep plan:";

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// A table cell: no tab or line break inside.
std::string cell(std::string text) {
  for (char& c : text)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return text;
}

std::vector<std::string> splitTabs(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    cells.push_back(line.substr(start, tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return cells;
}

std::string headerLine(const Sweep& sweep) {
  return std::string(kPlanTag) + " sweep_sha256 " + sweep.sha256 + " base_sha256 " +
         sweep.base_sha256 + " runs " + std::to_string(sweep.runCount());
}

Plan readPlan(const std::string& directory) {
  const std::string path = (fs::path(directory) / kPlanFile).string();
  std::error_code ec;
  if (!fs::is_directory(directory, ec))
    throw InputError(directory, "",
                     "not a run directory (plan it first: coop sweep plan SWEEP --out DIR)");
  if (!fs::exists(path, ec))
    throw InputError(path, "",
                     "missing: not a planned run directory (coop sweep plan SWEEP --out DIR)");
  std::istringstream in(io::readInputFile(path));
  Plan plan;
  plan.directory = directory;
  std::string line;
  std::getline(in, line);
  const std::string tag = kPlanTag;
  std::istringstream header(line.compare(0, tag.size(), tag) == 0 ? line.substr(tag.size()) : "");
  std::string key1, key2, key3;
  std::size_t runs = 0;
  header >> key1 >> plan.sweep_sha256 >> key2 >> plan.base_sha256 >> key3 >> runs;
  if (!header || key1 != "sweep_sha256" || key2 != "base_sha256" || key3 != "runs")
    throw InputError(path, "line 1", "not a coop sweep plan");
  std::getline(in, line);
  std::vector<std::string> columns = splitTabs(line);
  if (columns.size() < 2 || columns[0] != "index" || columns[1] != "scenario_sha256")
    throw InputError(path, "line 2", "expected the header row 'index, scenario_sha256, ...'");
  plan.columns.assign(columns.begin() + 2, columns.end());
  while (std::getline(in, line)) {
    std::vector<std::string> cells = splitTabs(line);
    const std::string where = "line " + std::to_string(plan.rows.size() + 3);
    if (cells.size() != columns.size())
      throw InputError(path, where, "expected " + std::to_string(columns.size()) + " cells");
    Plan::Row row;
    row.index = plan.rows.size();
    if (cells[0] != std::to_string(row.index))
      throw InputError(path, where, "expected run " + std::to_string(row.index));
    row.sha256 = cells[1];
    row.parameters.assign(cells.begin() + 2, cells.end());
    plan.rows.push_back(std::move(row));
  }
  if (plan.rows.size() != runs)
    throw InputError(
        path, "",
        "expected " + std::to_string(runs) + " runs, found " + std::to_string(plan.rows.size()));
  return plan;
}

}  // namespace

std::string runFolder(const std::string& directory, std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", index);
  return (fs::path(directory) / "runs" / name).string();
}

std::string planText(const Sweep& sweep) {
  std::string text = headerLine(sweep) + "\nindex\tscenario_sha256";
  for (const std::string& c : parameterColumns(sweep)) text += "\t" + cell(c);
  text += "\n";
  for (std::size_t index = 0; index < sweep.runCount(); ++index) {
    const RunSpec run = deriveRun(sweep, index);
    text += std::to_string(index) + "\t" + run.sha256;
    for (const std::string& c : parameterCells(sweep, run)) text += "\t" + cell(c);
    text += "\n";
  }
  return text;
}

bool planSweep(const std::string& sweep_path, const std::string& directory, std::size_t& runs) {
  const Sweep sweep = loadSweep(sweep_path);
  runs = sweep.runCount();
  const std::string plan_path = (fs::path(directory) / kPlanFile).string();
  std::error_code ec;
  if (fs::exists(plan_path, ec)) {
    const Plan existing = readPlan(directory);
    if (existing.sweep_sha256 != sweep.sha256)
      throw InputError(plan_path, "sweep_sha256",
                       "the run directory was planned from a different sweep file (sha256 " +
                           existing.sweep_sha256 + ", " + sweep_path + " has " + sweep.sha256 +
                           "); plan into another --out");
    if (existing.base_sha256 != sweep.base_sha256)
      throw InputError(plan_path, "base_sha256",
                       "the run directory was planned from a different base scenario (sha256 " +
                           existing.base_sha256 + ", " + sweep.base_path + " has " +
                           sweep.base_sha256 + "); plan into another --out");
    return false;
  }
  const std::string text = planText(sweep);
  fs::create_directories(directory, ec);
  if (!fs::is_directory(directory, ec))
    throw std::runtime_error("cannot create the run directory " + directory);
  sim::writeFileAtomically((fs::path(directory) / kSweepCopy).string(), sweep.text);
  sim::writeFileAtomically((fs::path(directory) / kBaseCopy).string(), sweep.base_text);
  if (!sweep.trajectory_file.empty())
    sim::writeFileAtomically((fs::path(directory) / kTrajectoryCopy).string(),
                             io::readInputFile(sweep.trajectory_file));
  sim::writeFileAtomically(plan_path, text);  // last: a plan.tsv means a complete directory
  return true;
}

RunDirectory openRunDirectory(const std::string& directory, bool check_runs) {
  Plan plan = readPlan(directory);
  const std::string sweep_path = (fs::path(directory) / kSweepCopy).string();
  const std::string base_path = (fs::path(directory) / kBaseCopy).string();
  const std::string plan_path = (fs::path(directory) / kPlanFile).string();
  const std::string sweep_sha = io::sha256OfFile(sweep_path);
  if (sweep_sha != plan.sweep_sha256)
    throw InputError(sweep_path, "",
                     "sha256 " + sweep_sha + " differs from the plan's " + plan.sweep_sha256 +
                         " (a different sweep file)");
  const std::string base_sha = io::sha256OfFile(base_path);
  if (base_sha != plan.base_sha256)
    throw InputError(base_path, "",
                     "sha256 " + base_sha + " differs from the plan's " + plan.base_sha256 +
                         " (a different base scenario)");
  const std::string trajectory_path = (fs::path(directory) / kTrajectoryCopy).string();
  std::error_code ec;
  Sweep sweep = loadSweep(sweep_path, base_path, check_runs,
                          fs::exists(trajectory_path, ec) ? trajectory_path : "");
  if (sweep.runCount() != plan.rows.size())
    throw InputError(plan_path, "",
                     "the sweep file has " + std::to_string(sweep.runCount()) + " runs, the plan " +
                         std::to_string(plan.rows.size()));
  if (parameterColumns(sweep) != plan.columns)
    throw InputError(plan_path, "line 2", "the parameter columns differ from the sweep file's");
  return RunDirectory{std::move(sweep), std::move(plan)};
}

Shard parseShard(const std::string& text, const std::string& option) {
  const std::size_t slash = text.find('/');
  const auto number = [&](const std::string& digits, std::size_t& out) {
    if (digits.empty() || digits.size() > 9) return false;
    for (char c : digits)
      if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    out = static_cast<std::size_t>(std::stoul(digits));
    return true;
  };
  Shard shard;
  if (slash == std::string::npos || !number(text.substr(0, slash), shard.index) ||
      !number(text.substr(slash + 1), shard.count))
    throw InputError(option, "", "expected I/N (shard I of N, 0 <= I < N), got '" + text + "'");
  if (shard.count == 0) throw InputError(option, "", "N must be >= 1 in I/N, got '" + text + "'");
  if (shard.index >= shard.count)
    throw InputError(option, "",
                     "shard index out of range: I must be below N in I/N, got '" + text + "'");
  return shard;
}

namespace {

/// Everything one run computes, kept for writing.
struct RunOutcome {
  std::string summary;
  std::string trajectory;  ///< empty unless the sweep keeps trajectories
  bool success = false;
};

bool successOf(const Sweep& sweep, const nlohmann::ordered_json& summary);

/// A copy that shares no YAML node with `sweep`. (A yaml-cpp Node assigned to rewrites the
/// node it refers to, so the copies are built, never assigned.)
Sweep deepCopy(const Sweep& sweep) {
  Sweep copy;
  copy.path = sweep.path;
  copy.text = sweep.text;
  copy.sha256 = sweep.sha256;
  copy.base_path = sweep.base_path;
  copy.base_text = sweep.base_text;
  copy.base_sha256 = sweep.base_sha256;
  copy.base = io::YamlValue(YAML::Clone(sweep.base.node()), sweep.base.file(), sweep.base.key());
  copy.trajectory_name = sweep.trajectory_name;
  copy.trajectory_file = sweep.trajectory_file;
  copy.plant = sweep.plant;
  copy.duration = sweep.duration;
  copy.seed = sweep.seed;
  copy.samples = sweep.samples;
  copy.trajectory = sweep.trajectory;
  for (const FixedChange& f : sweep.fixed)
    copy.fixed.push_back({f.key, f.path, YAML::Clone(f.value)});
  for (const Axis& axis : sweep.axes) {
    copy.axes.push_back(axis);
    std::vector<YAML::Node> values;
    for (const YAML::Node& v : axis.values) values.push_back(YAML::Clone(v));
    copy.axes.back().values = std::move(values);
  }
  copy.metrics = sweep.metrics;
  copy.success = sweep.success;
  copy.grid_points = sweep.grid_points;
  return copy;
}

}  // namespace

RunStatistics runSweep(const std::string& directory, unsigned jobs, Shard shard,
                       io::ProgressMode progress_mode) {
  const auto wall_start = Clock::now();
  RunStatistics stats;
  const RunDirectory run_directory = openRunDirectory(directory);
  const Sweep& sweep = run_directory.sweep;
  const Plan& plan = run_directory.plan;
  const std::string plan_path = (fs::path(directory) / kPlanFile).string();

  std::vector<std::size_t> todo;
  for (std::size_t index = shard.index; index < plan.rows.size(); index += shard.count) {
    ++stats.shard_runs;
    std::error_code ec;
    if (fs::exists(fs::path(runFolder(directory, index)) / "summary.json", ec))
      ++stats.skipped;
    else
      todo.push_back(index);
  }
  stats.open_seconds = secondsSince(wall_start);

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::exception_ptr error;
  const std::string sweep_name = fs::path(sweep.path).filename().string();
  std::size_t finished = 0;  // guarded by mutex
  std::unique_ptr<io::ProgressReporter> progress;
  if (!todo.empty())
    progress = std::make_unique<io::ProgressReporter>("coop sweep run", double(todo.size()), "runs",
                                                      progress_mode);

  const auto worker = [&] {
    RunStatistics mine;
    Sweep own_sweep = [&] {  // yaml-cpp nodes are not safe to read from several threads
      std::lock_guard<std::mutex> lock(mutex);
      return deepCopy(run_directory.sweep);
    }();
    const Sweep& sweep = own_sweep;
    while (!stop) {
      const std::size_t k = next++;
      if (k >= todo.size()) break;
      const std::size_t index = todo[k];
      try {
        auto t = Clock::now();
        const RunSpec run = deriveRun(sweep, index);
        if (run.sha256 != plan.rows[index].sha256)
          throw InputError(
              plan_path, "run " + std::to_string(index),
              "the derived scenario's sha256 " + run.sha256 + " differs from the plan's");
        const std::string name = sweep_name + " run " + std::to_string(index);
        sim::ClosedLoopScenario scenario;
        try {
          scenario =
              sim::readClosedLoopScenario(io::readScenario(io::YamlValue(run.document, name, "")));
        } catch (const InputError& e) {
          throw InputError(sweep.path, "run " + std::to_string(index) + ": " + e.key(), e.reason());
        }
        sim::RunOptions options;
        options.duration = sweep.duration > 0.0 ? sweep.duration : scenario.simulation.duration;
        options.noise = scenario.noise.enabled;
        options.seed = scenario.noise.seed;
        mine.derive_seconds += secondsSince(t);

        t = Clock::now();
        sim::RunResult result;
        try {
          auto plant = sim::makePlant(sweep.plant, scenario.model, scenario.simulation.reduced,
                                      scenario.simulation.reference);
          result = sim::runClosedLoop(scenario, *plant, options);
        } catch (const std::exception& e) {  // a run that cannot proceed is a result
          result = sim::RunResult();
          result.plant = sweep.plant;
          result.seed = options.seed;
          result.noise = options.noise && scenario.noise.enabled;
          result.duration = options.duration;
          result.failure = std::string("the run failed: ") + e.what();
        }
        mine.simulate_seconds += secondsSince(t);

        t = Clock::now();
        const std::string folder = runFolder(directory, index);
        std::error_code ec;
        fs::create_directories(folder, ec);
        std::vector<std::string> files;
        const sim::RunDescription description{name};
        if (sweep.trajectory) {
          sim::writeTrajectoryCsv((fs::path(folder) / "trajectory.csv").string(), scenario, result,
                                  description);
          files.push_back("trajectory.csv");
        }
        files.push_back("summary.json");
        nlohmann::ordered_json summary = sim::summaryJson(scenario, result, description, files, "");
        summary.erase("wall_time_s");  // the only entries that differ between equal runs
        summary.erase("real_time_factor");
        summary["sweep_run"] = {{"index", index}, {"scenario_sha256", run.sha256}};
        const bool success = successOf(sweep, summary);
        summary["sweep_run"]["success"] = success;
        sim::writeFileAtomically((fs::path(folder) / "summary.json").string(),
                                 summary.dump(2) + "\n");
        mine.write_seconds += secondsSince(t);
        ++mine.ran;
        if (success) ++mine.succeeded;
        std::lock_guard<std::mutex> lock(mutex);
        progress->update(double(++finished));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    stats.derive_seconds += mine.derive_seconds;
    stats.simulate_seconds += mine.simulate_seconds;
    stats.write_seconds += mine.write_seconds;
    stats.ran += mine.ran;
    stats.succeeded += mine.succeeded;
  };

  const unsigned threads =
      std::max(1u, std::min<unsigned>(jobs, static_cast<unsigned>(todo.size())));
  std::vector<std::thread> pool;
  for (unsigned j = 1; j < threads; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (progress) progress->finish();
  stats.wall_seconds = secondsSince(wall_start);
  return stats;
}

namespace {

bool successOf(const Sweep& sweep, const nlohmann::ordered_json& summary) {
  if (!summary.value("complete", false)) return false;
  for (const std::string& name : sweep.success) {
    const nlohmann::ordered_json* entry = findInSummary(summary, name);
    if (!entry || !entry->is_boolean() || !entry->get<bool>()) return false;
  }
  return true;
}

}  // namespace

}  // namespace coop::study
