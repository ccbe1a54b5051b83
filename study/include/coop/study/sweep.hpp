// Sweep files: a study over a base scenario (docs/sweeps.md). A sweep names its base scenario
// (relative to the sweep file), fixed changes (`set`), axes over scenario key paths (grids or
// random draws), the plant, the duration and the metrics to keep from each run's summary.json:
//
//   base: ../fixtures/paper_peeling.yaml
//   plant: reduced                      # or reference
//   duration: 20                        # [s] simulated per run
//   seed: 1                             # of the random draws (optional, 1)
//   samples: 1                          # random draws per grid point (optional, 1)
//   trajectory: false                   # also keep each run's trajectory.csv (optional)
//   set: {noise.enabled: false}         # key path -> value, before the axes (optional)
//   axes:
//     - key: noise.sensor_power         # any key path of the scenario: a.b[1].c
//       log_grid: {from: 1.0e-6, to: 0.2, count: 12}
//     - key: noise.seed
//       range: {from: 1, to: 20}        # whole numbers, step 1 (or step: N)
//     - key: object.mass
//       change: relative                # set (default), add, relative (multiplies)
//       uniform: {low: 0.8, high: 1.2}  # or normal: {mean, sd}, log_uniform: {low, high}
//     - key: arms[0].grasp.position     # a list: one draw per component
//       change: add
//       normal: {mean: 0, sd: 0.005}
//   metrics: [rms.y_error_m, acceptance.checks.path_z_step.value]
//   success: [acceptance.passed]        # booleans that must all hold (optional, this default)
//
// Grid axes combine as a product (the first axis outermost); the random axes are drawn per run
// from the sweep's seed and the run's index alone, so a run's scenario does not depend on
// which shard or machine derives it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "coop/io/yaml_read.hpp"
#include "coop/sim/plant.hpp"

namespace coop::study {

/// One step of a key path: a map entry (name) or a list entry (index).
struct KeyStep {
  std::string name;       ///< empty for a list index
  std::size_t index = 0;  ///< the list index (when name is empty)
};

/// Parses `a.b[1].c`; returns an empty list when the text is not a key path.
std::vector<KeyStep> parseKeyPath(const std::string& path);

/// How an axis value changes the base scenario's value at the key (`change:`).
enum class Change {
  Set,      ///< replaces it
  Add,      ///< is added to it
  Relative  ///< multiplies it
};
/// How a random axis draws (`uniform`, `normal`, `log_uniform`); None for a grid axis.
enum class Distribution {
  None,       ///< a grid (values)
  Uniform,    ///< uniform on (a, b)
  Normal,     ///< normal with mean a and standard deviation b
  LogUniform  ///< exp of uniform on (log a, log b)
};

/// One swept key.
struct Axis {
  std::string key;                                 ///< scenario key path
  std::vector<KeyStep> path;                       ///< parsed key
  Change change = Change::Set;                     ///< how a value applies
  Distribution distribution = Distribution::None;  ///< None: a grid
  double a = 0.0;                                  ///< low, or the mean (Normal)
  double b = 0.0;                                  ///< high, or the standard deviation (Normal)
  std::vector<YAML::Node> values;  ///< grid values (numbers, lists of numbers, or any node for set)
  std::size_t components = 1;      ///< numbers at the key (a list: its entries)
  bool logarithmic = false;        ///< log_grid or log_uniform (the report's scale)
  bool numeric = true;             ///< values are numbers (else: set to whatever is given)
};

/// A fixed change of the sweep's `set` section.
struct FixedChange {
  std::string key;            ///< scenario key path
  std::vector<KeyStep> path;  ///< parsed key
  YAML::Node value;           ///< the value set there
};

/// A parsed, validated sweep file.
struct Sweep {
  std::string path;         ///< the sweep file, as given
  std::string text;         ///< its bytes
  std::string sha256;       ///< of `text`
  std::string base_path;    ///< the base scenario's file (resolved against the sweep's folder)
  std::string base_text;    ///< its bytes
  std::string base_sha256;  ///< of `base_text`
  io::YamlValue base{YAML::Node(), "", ""};  ///< the parsed base scenario
  std::string trajectory_name;  ///< a trajectory base's `task.file` as written (else empty)
  /// The CSV every run of a trajectory base reads: `trajectory_name` resolved against the base
  /// scenario's folder, or a run directory's copy (else empty).
  std::string trajectory_file;
  sim::PlantKind plant = sim::PlantKind::Reduced;  ///< `plant:` the runs' plant
  double duration = 0.0;                           ///< [s] per run; <= 0: the scenario's
  std::uint64_t seed = 1;                          ///< `seed:` of the random draws
  std::size_t samples = 1;                         ///< `samples:` random draws per grid point
  bool trajectory = false;                         ///< `trajectory:` keep each run's trajectory.csv
  std::vector<FixedChange> fixed;                  ///< `set:`, applied before the axes
  std::vector<Axis> axes;                          ///< `axes:`, in order (the first outermost)
  std::vector<std::string> metrics;  ///< `metrics:` summary.json key paths kept per run
  std::vector<std::string> success;  ///< `success:` booleans that must all hold
  std::size_t grid_points = 1;       ///< product of the grid sizes

  /// The number of runs: grid points times samples.
  std::size_t runCount() const { return grid_points * samples; }
};

/// Loads and validates a sweep file; `base_override` (non-empty) replaces the base scenario
/// file the sweep names and `trajectory_override` (non-empty) a trajectory base's CSV (a run
/// directory keeps its own copies). Every derived scenario is checked when `check_runs` is set.
/// Throws io::InputError naming the file and key.
Sweep loadSweep(const std::string& path, const std::string& base_override = "",
                bool check_runs = true, const std::string& trajectory_override = "");

/// One run of a sweep: its parameter values (one node per axis: a number, a list, or the given
/// node) and the derived scenario.
struct RunSpec {
  std::size_t index = 0;               ///< the run's index
  std::vector<YAML::Node> parameters;  ///< one per axis
  YAML::Node document;  ///< the derived scenario (a trajectory task's file: Sweep::trajectory_file)
  std::string text;     ///< its YAML text, as derived (`task.file` as the base has it)
  std::string sha256;   ///< sim::scenarioInputsSha256 of `text` (and a trajectory task's CSV)
};

/// The run `index` (< runCount()) of the sweep.
RunSpec deriveRun(const Sweep& sweep, std::size_t index);

/// Column names of the parameters (one per axis, or `key[j]` per component of a random list).
std::vector<std::string> parameterColumns(const Sweep& sweep);
/// The run's parameter values as text, in parameterColumns order.
std::vector<std::string> parameterCells(const Sweep& sweep, const RunSpec& run);

/// A number in the shortest form that reads back to the same double.
std::string formatNumber(double x);

}  // namespace coop::study
