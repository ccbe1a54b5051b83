// The framework of `coop verify`: a check is a named function that compares one
// thing with another over a number of samples and returns a CheckResult (tolerance, worst
// measured error, pass/fail, extra rows, figure data and printed-equation adjudications).
// Checks live in a CheckRegistry; runChecks runs them in order with a progress line and
// collects the results with the run's metadata for the report writers (report.hpp).
//
// The same check functions are asserted by the Catch2 suite verify_tests, so the report and
// the suite cannot disagree.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "coop/io/progress.hpp"
#include "coop/verification/reference_results.hpp"  // PrintedEquationResult, shared with the reference suites

namespace coop::verification {

/// One curve (or one histogram) of a figure.
struct FigureSeries {
  std::string label;      ///< the legend entry
  std::vector<double> x;  ///< abscissae (histogram: bin centres)
  std::vector<double> y;  ///< ordinates, as many as x (histogram: counts)
};

/// Figure data; the report renders it with gnuplot to SVG.
struct Figure {
  /// How the series are drawn.
  enum class Kind {
    Lines,     ///< polylines
    Points,    ///< markers
    Histogram  ///< bars at the bin centres
  };
  std::string id;                    ///< file-name safe, unique within a report
  std::string title;                 ///< the figure's heading
  std::string x_label;               ///< the x axis's label (units included)
  std::string y_label;               ///< the y axis's label (units included)
  Kind kind = Kind::Lines;           ///< how the series are drawn
  bool log_y = false;                ///< logarithmic y axis (only positive values are drawn)
  std::vector<FigureSeries> series;  ///< the curves, drawn in order
  std::string caption;               ///< text below the figure
  /// A figure another part already rendered (e.g. `coop simulate`'s Fig. 7-14): its SVG text,
  /// inlined as it is (series are then ignored).
  std::string svg;
};

/// Histogram of one or more groups of values (log10 of each value when `log10_values`, for
/// error distributions; exact zeros count as 1e-18): one series per group, bin centres and
/// counts, `bins` equal bins shared by all groups between the extreme values.
Figure histogramFigure(const std::string& id, const std::string& title, const std::string& x_label,
                       const std::vector<std::pair<std::string, std::vector<double>>>& groups,
                       bool log10_values, int bins = 30);

/// Keeps at most `max_points` evenly spaced samples of a series (first and last kept).
FigureSeries thinned(const FigureSeries& series, std::size_t max_points = 1500);

/// One extra row of a check's table: a quantity and its value (as text, units included).
struct ResultRow {
  std::string quantity;  ///< what the row states
  std::string value;     ///< its value, as text with units
};

/// The outcome of one check.
struct CheckResult {
  std::string name;          ///< short identifier, e.g. "reduced_vs_newton_euler"
  std::string title;         ///< one line for humans
  std::string compared;      ///< what was compared with what
  std::string metric;        ///< what the error measures
  std::string unit;          ///< the unit of tolerance and worst_error ("" = relative, 1)
  double tolerance = 0.0;    ///< the largest error that passes (unit `unit`)
  double worst_error = 0.0;  ///< the largest measured error (same metric as the tolerance)
  std::string worst_at;      ///< where the worst error occurred
  long samples = 0;          ///< how many comparisons were made
  bool passed = false;       ///< the verdict (judge() for a judged check)
  /// An informational row (reported as INFO, not judged): `passed` then only says that the
  /// measurement itself ran (e.g. the closed loop with noise, whose RMS errors are reported).
  bool informational = false;
  /// Not applicable to the system checked (passed is then true; the reason is in notes).
  bool not_applicable = false;
  /// The input changed since the stored result (a golden case's scenario file): not compared,
  /// reported as changed (passed is false).
  bool changed_input = false;
  /// The system checked: the scenario file (empty: the built-in systems).
  std::string system;
  double seconds = 0.0;                                  ///< wall time, set by the runner
  std::vector<ResultRow> rows;                           ///< extra rows of the check's table
  std::vector<Figure> figures;                           ///< figures of the check's section
  std::vector<PrintedEquationResult> printed_equations;  ///< the paper's printed equations judged
  std::vector<std::string> notes;                        ///< remarks, one paragraph each

  /// passed = (worst_error <= tolerance) and worst_error is finite.
  void judge();
  /// "pass", "fail", "info", "not_applicable" or "changed".
  std::string verdict() const;
  /// Appends a row to `rows`.
  void addRow(const std::string& quantity, const std::string& value) {
    rows.push_back({quantity, value});
  }
};

struct UserSystem;  // user_system.hpp

/// Settings every check receives.
struct CheckContext {
  /// The user's system (coop verify SCENARIO); null: the built-in systems.
  std::shared_ptr<const UserSystem> system;
  bool quick = false;      ///< reduced sample sizes (the CTest run)
  std::uint64_t seed = 1;  ///< base seed; each check derives its own stream from it
  /// Deterministic seed for the check named `name` (independent of the order checks run in).
  std::uint64_t seedFor(const std::string& name) const;
};

/// A registered check: its name, its title and the function that runs it.
struct Check {
  std::string name;   ///< short identifier (the default of CheckResult::name)
  std::string title;  ///< one line for humans (the default of CheckResult::title)
  std::function<CheckResult(const CheckContext&)> run;  ///< runs the check
};

/// An ordered list of checks.
class CheckRegistry {
 public:
  /// Appends a check (run after those added before it).
  void add(Check check);
  /// The checks, in order.
  const std::vector<Check>& checks() const { return checks_; }
  /// Only the checks whose names contain one of `filters` (all when `filters` is empty).
  CheckRegistry filtered(const std::vector<std::string>& filters) const;

 private:
  std::vector<Check> checks_;
};

/// The registry `coop verify` runs: every check of checks.hpp, in report order.
CheckRegistry builtinChecks();

/// Facts about the run, for the report's summary.
struct RunMetadata {
  std::string date_utc;      ///< when the run started: "YYYY-MM-DD HH:MM:SS UTC"
  std::string machine;       ///< uname: system, release, architecture, host
  std::string cpu_model;     ///< /proc/cpuinfo "model name", and the number of CPUs
  std::string build_type;    ///< CMAKE_BUILD_TYPE of the build
  std::string git_revision;  ///< the source revision (see collectRunMetadata)
  std::string command;       ///< the command line run
  std::uint64_t seed = 0;    ///< CheckContext::seed
  bool quick = false;        ///< CheckContext::quick
  double seconds = 0.0;      ///< wall time of the whole run (set by the caller)
};

/// Date, machine, CPU, build type (compile time), git revision (the build tree's configure
/// time, else "unknown"), `command`, and the seed and quick flag of `context`; `seconds` is
/// left 0.
RunMetadata collectRunMetadata(const CheckContext& context, const std::string& command);

/// A user's system in the report: the scenario file, its SHA-256, N and the checks run on it.
struct SystemSummary {
  std::string path;        ///< the scenario file, as given
  std::string sha256;      ///< of its bytes
  int arms = 0;            ///< N
  std::string checks_run;  ///< the names of the checks run on it, comma separated
};

/// A whole `coop verify` run: what the report writers (report.hpp) render.
struct VerificationRun {
  RunMetadata metadata;                ///< facts about the run
  std::vector<SystemSummary> systems;  ///< empty: the built-in systems only
  std::vector<CheckResult> results;    ///< in the registry's order
  /// Printed-equation records read from other suites' JSON files (source: the file).
  std::vector<std::pair<std::string, PrintedEquationResult>> external_printed_equations;

  /// True when every result passed (failedChecks() is empty).
  bool allPassed() const;
  /// The names of the results that did not pass, in order.
  std::vector<std::string> failedChecks() const;
};

/// How runChecks runs the checks.
struct CheckRunOptions {
  int jobs = 1;  ///< checks run at the same time (threads); the results do not depend on it
  io::ProgressMode progress = io::ProgressMode::Automatic;  ///< progress on stderr
};

/// The number of cores: the default of `coop verify --jobs`.
int defaultCheckJobs();

/// Runs every check of `registry`, `options.jobs` at a time, and returns the results in the
/// registry's order (identical for any number of jobs: each check has its own seed). A check
/// that throws becomes a failed result whose note is the exception's message. Progress on
/// stderr (coop/io/progress.hpp).
std::vector<CheckResult> runChecks(const CheckRegistry& registry, const CheckContext& context,
                                   const CheckRunOptions& options = CheckRunOptions());

}  // namespace coop::verification
