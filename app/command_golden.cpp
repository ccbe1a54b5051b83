// `coop golden`: golden-trajectory regression of any system (verification/lib golden.hpp).
//   coop golden record SCENARIO --dir DIR [--name NAME] [--duration T] [--rate HZ]
//                      [--plant reference|reduced] [--tolerance GROUP=VALUE ...]
//   coop golden check DIR [--quick] [--json] [--junit FILE]
//   coop golden update DIR [--case NAME ...]
//   coop golden [--dir DIR] [--quick] [--update]   (the built-in set of the data directory:
//                                                   check, or update in place)
// check: exit 1 when a column is above its tolerance or a case's scenario file changed.
// Every file is written through a temporary name and a rename, after every simulation ran.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_values.hpp"
#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/progress.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/run_limits.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/golden.hpp"
#include "coop/verification/report.hpp"

namespace coop::cli {

namespace {

namespace v = coop::verification;

struct GoldenOptions {
  std::string directory;
  bool update = false;
  bool quick = false;
  bool json = false;
  bool quiet = false;  // no progress on stderr
  std::string junit;
  std::vector<std::string> cases;
  std::string scenario;
  std::string name;
  std::string duration;  // empty: the scenario's
  std::string rate;      // empty: 10 Hz
  std::string plant = "reference";
  std::vector<std::string> tolerances;
};

/// Prints one line per column; returns the number of columns above tolerance.
int printDifferences(std::ostream& out, const std::vector<v::GoldenColumnDifference>& differences) {
  int above = 0;
  for (const auto& d : differences) {
    out << "  " << std::left << std::setw(28) << d.file << std::setw(10) << d.column
        << " max |diff| " << std::setw(12) << d.max_difference << " " << std::setw(4) << d.unit
        << " at t = " << std::setw(6) << d.at_time << " s (tolerance " << d.tolerance << ")";
    if (!d.passed()) out << "  ABOVE TOLERANCE from t = " << d.first_above_time << " s";
    out << "\n";
    if (!d.passed()) ++above;
  }
  return above;
}

v::GoldenTolerances parseTolerances(const std::vector<std::string>& specs) {
  v::GoldenTolerances tolerances = v::goldenDefaultTolerances();
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    const std::string group = spec.substr(0, eq);
    if (eq == std::string::npos || tolerances.count(group) == 0)
      throw io::InputError("--tolerance", spec,
                           "expected GROUP=VALUE with GROUP one of time, position, orientation, "
                           "velocity, wrench");
    tolerances[group] = optionNumber("--tolerance " + group, spec.substr(eq + 1), 0.0, 1e300);
  }
  return tolerances;
}

void stamp(v::GoldenCase& c, const std::string& command) {
  const v::RunMetadata m = v::collectRunMetadata(v::CheckContext{}, command);
  c.command = command;
  c.revision = m.git_revision;
  c.date = m.date_utc;
}

void runRecord(const GoldenOptions& o) {
  v::GoldenRecordOptions options;
  options.name = o.name;
  if (!o.duration.empty())
    options.duration = optionNumber("--duration", o.duration, 1e-9, sim::kMaxDuration);
  options.rate = o.rate.empty() ? 10.0 : optionNumber("--rate", o.rate, 1e-9, sim::kMaxControlRate);
  options.plant = o.plant;
  options.tolerances = parseTolerances(o.tolerances);
  v::GoldenSet set;
  if (std::filesystem::exists(std::filesystem::path(o.directory) / "manifest.json"))
    set = v::readGoldenSet(o.directory);
  else if (std::filesystem::exists(o.directory) && !std::filesystem::is_directory(o.directory))
    throw io::InputError(o.directory, "", "is not a directory");
  v::GoldenCase c = v::makeScenarioCase(o.scenario, o.directory, options);
  std::ostringstream command;
  command << "coop golden record " << o.scenario << " --dir " << o.directory << " --name " << c.name
          << " --duration " << c.duration << " --rate " << c.rate << " --plant " << c.plant;
  for (const std::string& t : o.tolerances) command << " --tolerance " << t;
  stamp(c, command.str());
  std::cerr << "simulating " << c.name << " on the " << c.plant << " plant (" << c.duration
            << " s)\n";
  const v::GoldenTrajectory g = v::simulateGoldenCase(c, o.directory);
  const bool replaced = v::putGoldenCase(set, c, g);
  v::writeGoldenSet(o.directory, set);
  std::cout << (replaced ? "replaced " : "added ") << c.name << " (" << g.rows.size()
            << " rows, scenario " << c.scenario << ", sha256 " << c.scenario_sha256 << ") in "
            << o.directory << "/manifest.json; " << set.cases.size() << " case(s)\n";
}

/// Re-records the named cases (all when `names` is empty) in place.
void runUpdate(const std::string& directory, const std::vector<std::string>& names, bool quiet) {
  v::GoldenSet set = v::readGoldenSet(directory);
  for (const std::string& name : names) {
    bool found = false;
    for (const v::GoldenCase& c : set.cases) found = found || c.name == name;
    if (!found)
      throw io::InputError((std::filesystem::path(directory) / "manifest.json").string(), name,
                           "no such case");
  }
  v::GoldenSet updated = set;
  const std::size_t selected_count = names.empty() ? set.cases.size() : names.size();
  io::ProgressReporter progress("coop golden update", double(selected_count), "cases",
                                io::progressMode(quiet));
  std::size_t done = 0;
  std::ostringstream changes;  // printed once the progress line is closed
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    v::GoldenCase c = set.cases[i];
    bool selected = names.empty();
    for (const std::string& name : names) selected = selected || name == c.name;
    if (!selected) continue;
    if (c.kind == "scenario")
      c.scenario_sha256 = v::scenarioInputsSha256(
          (std::filesystem::path(directory) / c.scenario).lexically_normal().string());
    const std::string record_command = c.command;
    stamp(c, record_command.empty() ? "coop golden update" : record_command);
    progress.update(double(done), c.name);
    const v::GoldenTrajectory g = v::simulateGoldenCase(c, directory);
    progress.update(double(++done), c.name);
    changes << c.name << ".csv against the previous version:\n";
    printDifferences(changes, v::compareGoldenTrajectories(set.trajectories[i], g));
    updated.cases[i] = c;
    updated.trajectories[i] = g;
  }
  progress.finish();
  v::writeGoldenSet(directory, updated);
  std::cout << "updated " << selected_count << " of " << set.cases.size() << " case(s) in "
            << directory << "\n";
}

void runCheck(const GoldenOptions& o) {
  const v::GoldenSet set = v::readGoldenSet(o.directory);
  std::ostringstream out;  // printed once the progress line is closed
  out << "golden set " << o.directory << ": " << set.cases.size() << " case(s)\n";
  std::vector<v::CheckResult> results;
  int regressions = 0, changed = 0;
  io::ProgressReporter progress("coop golden check", double(set.cases.size()), "cases",
                                io::progressMode(o.quiet));
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    progress.update(double(i), set.cases[i].name);
    const v::GoldenCaseOutcome outcome = v::checkGoldenCase(set, i, o.directory, o.quick);
    progress.update(double(i + 1), set.cases[i].name);
    results.push_back(v::goldenOutcomeResult(outcome, set.cases[i]));
    if (outcome.status == v::GoldenCaseOutcome::Status::ScenarioChanged) {
      ++changed;
      out << set.cases[i].name << ": CHANGED scenario " << set.cases[i].scenario
          << " (sha256 recorded " << set.cases[i].scenario_sha256 << ", now "
          << outcome.current_sha256 << "): not compared; coop golden update " << o.directory
          << " --case " << set.cases[i].name << " re-records it\n";
      continue;
    }
    out << set.cases[i].name << ".csv (" << outcome.rows << " rows compared):\n";
    if (printDifferences(out, outcome.differences) > 0) {
      ++regressions;
      out << "  REGRESSION: first above tolerance: " << outcome.firstAbove() << "\n";
    }
  }
  progress.finish();
  (o.json ? std::cerr : std::cout) << out.str() << std::flush;
  if (o.json) {
    const v::RunMetadata m = v::collectRunMetadata(v::CheckContext{}, "coop golden check");
    std::cout << v::resultsJson(results, m) << std::flush;
  }
  if (!o.junit.empty())
    sim::writeFileAtomically(o.junit, v::junitXml("coop golden check " + o.directory, results));
  if (regressions + changed > 0) {
    std::ostringstream message;
    message << regressions << " case(s) above tolerance, " << changed
            << " case(s) with a changed scenario file (coop golden update re-records a case "
               "when the change is intended)";
    throw std::runtime_error(message.str());
  }
  (o.json ? std::cerr : std::cout) << "every golden case matches within its tolerances\n";
}

}  // namespace

void registerGoldenCommand(CLI::App& app) {
  auto o = std::make_shared<GoldenOptions>();
  CLI::App* golden = app.add_subcommand(
      "golden",
      "Golden-trajectory regression: record a scenario's trajectory, check a golden directory "
      "against a fresh run (exit 1 on a difference above tolerance), update cases in place. "
      "Without a subcommand: the built-in set (fixtures/golden of the data directory)");
  golden->require_subcommand(0, 1);
  golden->add_option("--dir", o->directory, "golden directory (default: the built-in set)");
  golden->add_flag("--update", o->update, "re-record every case in place");
  golden->add_flag("--quick", o->quick, "compare scenario cases over their first 4 s");
  golden->add_flag("--quiet", o->quiet, "no progress line on stderr");

  CLI::App* record = golden->add_subcommand(
      "record", "Simulate SCENARIO and add (or replace) its case in DIR, keeping the others");
  record->add_option("scenario", o->scenario, "closed-loop scenario file")->required();
  record->add_option("--dir", o->directory, "golden directory (created if needed)")->required();
  record->add_option("--name", o->name, "case name (default: the scenario file's stem)");
  record->add_option("--duration", o->duration, "simulated time [s] (default: the scenario's)");
  record->add_option("--rate", o->rate, "rows per second [Hz] (default 10)");
  record->add_option("--plant", o->plant, "reference (default) or reduced");
  record->add_option("--tolerance", o->tolerances,
                     "GROUP=VALUE absolute tolerance of a column group (time, position, "
                     "orientation, velocity, wrench); repeatable");
  record->callback([o] { runRecord(*o); });

  CLI::App* check = golden->add_subcommand(
      "check", "Re-run every case of DIR and compare column by column (exit 1 on a regression)");
  check->add_option("dir", o->directory, "golden directory")->required();
  check->add_flag("--quick", o->quick, "compare scenario cases over their first 4 s");
  check->add_flag("--json", o->json, "results as JSON on stdout (the text goes to stderr)");
  check->add_option("--junit", o->junit, "write JUnit XML to FILE");
  check->add_flag("--quiet", o->quiet, "no progress line on stderr");
  check->callback([o] { runCheck(*o); });

  CLI::App* update = golden->add_subcommand(
      "update", "Re-record cases of DIR in place (all, or --case NAME) and print what changed");
  update->add_option("dir", o->directory, "golden directory")->required();
  update->add_option("--case", o->cases, "only these cases (repeatable)");
  update->add_flag("--quiet", o->quiet, "no progress line on stderr");
  update->callback([o] { runUpdate(o->directory, o->cases, o->quiet); });

  golden->callback([o, golden] {
    if (!golden->get_subcommands().empty()) return;
    if (o->directory.empty()) o->directory = v::defaultGoldenDirectory();
    if (o->update && o->quick)
      throw io::InputError("command line", "--quick", "cannot be combined with --update");
    if (!o->update) return runCheck(*o);
    if (std::filesystem::exists(std::filesystem::path(o->directory) / "manifest.json"))
      return runUpdate(o->directory, {}, o->quiet);
    // A new directory: the built-in set.
    v::GoldenSet set;
    for (v::GoldenCase c : v::generateGoldenCases(o->directory)) {
      stamp(c, "coop golden --update --dir " + o->directory);
      std::cerr << "simulating " << c.name << "\n";
      v::putGoldenCase(set, c, v::simulateGoldenCase(c, o->directory));
    }
    v::writeGoldenSet(o->directory, set);
    std::cout << "wrote the built-in golden set (" << set.cases.size() << " cases) to "
              << o->directory << "\n";
  });
}

}  // namespace coop::cli
