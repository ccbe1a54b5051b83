// Golden-trajectory regression: stored trajectories of a system (one CSV per case) and a
// manifest.json that says how each was made, re-simulated and compared column by column by
// `coop golden check DIR`, recorded by `coop golden record SCENARIO --dir DIR`, re-recorded in
// place by `coop golden update DIR`, and compared by the golden_regression check of
// `coop verify` for the built-in set (fixtures/golden, one such directory).
//
// A case is either
//  - "scenario": a closed-loop scenario file (its path stored relative to the manifest and its
//    SHA-256, so an edited file is reported as changed rather than as a regression), run on the
//    reference or the reduced plant with noise off, sampled at `rate` for `duration` s: tool
//    position, object pose and h_e; or
//  - "smooth_input": a system given in full in the manifest (model, initial state, sinusoidal
//    x_o^d and constant h_i^d; the built-in random systems), on the reference plant: object pose
//    and twist.
//
// Tolerances are absolute and set per column group (time, position, orientation, velocity,
// wrench; goldenDefaultTolerances). The defaults: 1e-9 m and 1e-9 on quaternion components,
// 1e-8 m/s and rad/s, 1e-6 N and N m. The reference integrates with an error-controlled
// integrator at accuracy 1e-10; a compiler or flag change perturbs rounding at 1e-16, which the
// error control can turn into a different step sequence, i.e. a difference of the order of the
// integration error (see goldenToleranceRationale), not of the rounding. The tolerance sits
// about 100x above that and far below any change of the physics.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coop/verification/check.hpp"

namespace coop::verification {

/// Absolute tolerance per column group: "time", "position", "orientation", "velocity",
/// "wrench".
using GoldenTolerances = std::map<std::string, double>;

/// The defaults of every group.
GoldenTolerances goldenDefaultTolerances();
/// The group of a column unit ("s", "m", "1", "m/s", "rad/s", "N", "N m"). Throws
/// std::invalid_argument for another unit.
std::string goldenColumnGroup(const std::string& unit);
/// Why the default tolerances are what they are (for the manifest and the report).
std::string goldenToleranceRationale();

/// fixtures/golden of the data directory (data_directory.hpp).
std::string defaultGoldenDirectory();

/// One column of a golden CSV.
struct GoldenColumn {
  std::string name;        ///< the CSV header's column name
  std::string unit;        ///< its unit ("s", "m", "1", "m/s", "rad/s", "N", "N m")
  std::string group;       ///< goldenColumnGroup(unit)
  double tolerance = 0.0;  ///< absolute, the case's tolerance of the group
};

/// One golden trajectory: rows of numbers, the first column is the time t [s].
struct GoldenTrajectory {
  std::string name;                       ///< case name; the CSV is `<name>.csv`
  std::vector<GoldenColumn> columns;      ///< the CSV's columns, time first
  std::vector<std::vector<double>> rows;  ///< one value per column each, by time
};

/// How one case is made (its manifest entry without the columns).
struct GoldenCase {
  std::string name;                 ///< unique within the set; the CSV's stem
  std::string description;          ///< one line for humans
  std::string kind;                 ///< "scenario" or "smooth_input"
  std::string scenario;             ///< scenario: path relative to the manifest's directory
  std::string scenario_sha256;      ///< scenario: scenarioInputsSha256 when recorded
  std::string plant = "reference";  ///< scenario: "reference" or "reduced"
  double duration = 0.0;            ///< [s]
  double rate = 0.0;                ///< rows per second [Hz]
  GoldenTolerances tolerances = goldenDefaultTolerances();  ///< per column group
  std::string command;                                      ///< the command that recorded it
  std::string revision;                                     ///< git revision of the recording build
  std::string date;                                         ///< UTC
  nlohmann::ordered_json definition;  ///< smooth_input: model, initial_state, input, accuracy
};

/// The built-in cases of fixtures/golden: the paper's scenario (path relative to the golden
/// directory `directory`) and the random systems drawn from fixed seeds.
std::vector<GoldenCase> generateGoldenCases(const std::string& directory);

/// Options of `coop golden record`.
struct GoldenRecordOptions {
  std::string name;                 ///< default: the scenario file's stem
  double duration = -1.0;           ///< < 0: the scenario's duration
  double rate = 10.0;               ///< must divide the scenario's output rate
  std::string plant = "reference";  ///< "reference" or "reduced"
  GoldenTolerances tolerances = goldenDefaultTolerances();  ///< per column group
};

/// A scenario case for `scenario_path` (as the user gave it) stored in `directory`: checks the
/// file (a regular file that loads as a closed-loop scenario), its SHA-256 and the options.
/// Throws coop::io::InputError naming the file or option and the reason.
GoldenCase makeScenarioCase(const std::string& scenario_path, const std::string& directory,
                            const GoldenRecordOptions& options);

/// The SHA-256 a scenario case records: of the scenario file's bytes; for a `trajectory` task,
/// of the file's bytes followed by its CSV file's (an edited CSV is a changed scenario too).
/// Throws coop::io::InputError when the file cannot be read or does not load.
std::string scenarioInputsSha256(const std::string& scenario_path);

/// Simulates a case up to `until` seconds (< 0: the case's duration); a scenario case's file is
/// found relative to `directory`.
GoldenTrajectory simulateGoldenCase(const GoldenCase& golden_case, const std::string& directory,
                                    double until = -1.0);

/// What is stored in a golden directory.
struct GoldenSet {
  std::vector<GoldenCase> cases;               ///< manifest.json's entries, in order
  std::vector<GoldenTrajectory> trajectories;  ///< same order as cases
};

/// Reads `<dir>/manifest.json` and every CSV it names, checking the headers and every row. Throws
/// coop::io::InputError naming the file and the reason when something is missing or malformed.
GoldenSet readGoldenSet(const std::string& directory);

/// Writes every CSV (%.17g) and then manifest.json, each through a temporary name and a rename.
/// Creates the directory.
void writeGoldenSet(const std::string& directory, const GoldenSet& set);

/// Adds `golden_case` with its trajectory to `set`, replacing the case of the same name (in
/// place) and keeping every other one. Returns true when it replaced one.
bool putGoldenCase(GoldenSet& set, const GoldenCase& golden_case,
                   const GoldenTrajectory& trajectory);

/// Largest difference of one column between a stored and a fresh trajectory.
struct GoldenColumnDifference {
  std::string file;                ///< the stored CSV's file name
  std::string column;              ///< the column's name
  std::string unit;                ///< the column's unit
  double max_difference = 0.0;     ///< max |stored - fresh| (+infinity: missing rows or columns)
  double at_time = 0.0;            ///< the time of that row [s]
  double tolerance = 0.0;          ///< the column's absolute tolerance
  double first_above_time = -1.0;  ///< first time above tolerance (< 0: never)
  /// max_difference <= tolerance (false for NaN).
  bool passed() const { return max_difference <= tolerance; }
};

/// Compares the rows of `fresh` with those of `stored` at the same times (the rows of `stored`
/// up to fresh's last time). A missing row or column is a difference of +infinity.
std::vector<GoldenColumnDifference> compareGoldenTrajectories(const GoldenTrajectory& stored,
                                                              const GoldenTrajectory& fresh);

/// The outcome of re-running one stored case.
struct GoldenCaseOutcome {
  /// The verdict.
  enum class Status {
    Pass,            ///< every column within its tolerance
    Regression,      ///< a column above its tolerance (or missing rows or columns)
    ScenarioChanged  ///< the scenario file's SHA-256 differs from the recorded one: not run
  };
  std::string name;                                 ///< the case's name
  Status status = Status::Pass;                     ///< the verdict
  std::string current_sha256;                       ///< scenario cases: of the file now
  long rows = 0;                                    ///< rows of the fresh trajectory
  std::vector<GoldenColumnDifference> differences;  ///< one per stored column
  /// The worst column difference as a fraction of its tolerance.
  double worstFraction() const;
  /// "column at t = T s" of the first row above tolerance ("" when none).
  std::string firstAbove() const;
};

/// Re-simulates case `index` of `set` (stored in `directory`; quick: scenario cases up to 4 s)
/// and compares it; a scenario whose file's SHA-256 changed is not simulated.
GoldenCaseOutcome checkGoldenCase(const GoldenSet& set, std::size_t index,
                                  const std::string& directory, bool quick);

/// The outcome as a check result (name "golden:<case>", metric: worst |diff| / tolerance).
CheckResult goldenOutcomeResult(const GoldenCaseOutcome& outcome, const GoldenCase& golden_case);

/// `coop verify`'s golden_regression on the built-in set (fixtures/golden of the data
/// directory; quick: the scenario case up to 4 s); worst error = the largest column difference
/// as a fraction of its tolerance.
CheckResult checkGoldenRegression(const CheckContext& context);

/// The same against the golden set in `directory`.
CheckResult checkGoldenRegressionIn(const std::string& directory, bool quick);

}  // namespace coop::verification
