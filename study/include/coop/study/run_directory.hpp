// A study's run directory (docs/sweeps.md):
//   DIR/sweep.yaml          the sweep file, copied byte for byte
//   DIR/base.yaml           its base scenario, copied (the directory is self-contained)
//   DIR/plan.tsv            `# coop sweep plan: sweep_sha256 H base_sha256 H runs N`, a header
//                           row, then one row per run: index, the derived scenario's sha256,
//                           the parameter values
//   DIR/runs/INDEX/         summary.json (and trajectory.csv), each written atomically; a run
//                           whose summary.json exists is finished and skipped on restart
//   DIR/results.csv, DIR/report.md, DIR/report.html, DIR/figures/   (collect)
//   DIR/slurm/              array.sbatch, collect.sbatch, submit.sh   (slurm)
// Everything a run writes depends on the sweep file, the base scenario and the run's index
// alone (no wall times), so the same study gives the same bytes run by run whether it runs in
// one process, sharded, or as a Slurm array.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coop/io/progress.hpp"
#include "coop/study/sweep.hpp"

namespace coop::study {

/// A run directory's plan, read back.
struct Plan {
  std::string directory;             ///< DIR, as given
  std::string sweep_sha256;          ///< of the sweep file's bytes
  std::string base_sha256;           ///< of the base scenario's bytes
  std::vector<std::string> columns;  ///< the parameter columns
  /// One planned run.
  struct Row {
    std::size_t index = 0;                ///< the run's index
    std::string sha256;                   ///< of the derived scenario's YAML text
    std::vector<std::string> parameters;  ///< its parameter values, in `columns` order
  };
  std::vector<Row> rows;  ///< one per run, by index
};

/// The plan file's text for `sweep` (every run derived).
std::string planText(const Sweep& sweep);

/// `coop sweep plan`: validates the sweep and writes DIR (created). A DIR planned from the same
/// sweep file and base is left as it is (returns false); one from another sweep is refused
/// (io::InputError naming DIR/plan.tsv). Returns true when the plan was written; `runs` is set
/// to the sweep's run count either way.
bool planSweep(const std::string& sweep_path, const std::string& directory, std::size_t& runs);

/// A planned run directory, opened.
struct RunDirectory {
  Sweep sweep;  ///< DIR/sweep.yaml with DIR/base.yaml as its base
  Plan plan;    ///< DIR/plan.tsv
};
/// Opens a planned run directory: the sweep copy with its base copy, checked against the plan's
/// sha256s, run count and parameter columns (io::InputError naming the file when they differ).
/// `check_runs` as loadSweep's (every derived scenario checked).
RunDirectory openRunDirectory(const std::string& directory, bool check_runs = false);

/// `--shard I/N`: the runs whose index is I modulo N.
struct Shard {
  std::size_t index = 0;  ///< I
  std::size_t count = 1;  ///< N
};
/// Parses I/N (0 <= I < N); io::InputError naming `option` otherwise.
Shard parseShard(const std::string& text, const std::string& option);

/// What `coop sweep run` did, and what its parts cost (seconds summed over the runs).
struct RunStatistics {
  std::size_t shard_runs = 0;     ///< runs of the shard
  std::size_t skipped = 0;        ///< of those, already finished (a summary.json exists)
  std::size_t ran = 0;            ///< run now
  std::size_t succeeded = 0;      ///< of those, the ones whose success entries all hold
  double open_seconds = 0.0;      ///< reading and checking the run directory
  double derive_seconds = 0.0;    ///< overrides, YAML text, sha256, scenario readers
  double simulate_seconds = 0.0;  ///< the closed loop
  double write_seconds = 0.0;     ///< summary.json (and trajectory.csv)
  double wall_seconds = 0.0;      ///< the whole call, wall clock
};

/// `coop sweep run`: executes the shard's unfinished runs with `jobs` worker threads (at least
/// one). A run whose plant fails is a result (a summary saying why); io::InputError for a run
/// directory that does not match its plan.
/// @param directory the run directory (coop sweep plan)
/// @param jobs      worker threads
/// @param shard     the runs to execute (index modulo count)
/// @param progress  how the count of finished runs is shown on stderr (io::ProgressReporter)
RunStatistics runSweep(const std::string& directory, unsigned jobs, Shard shard,
                       io::ProgressMode progress = io::ProgressMode::Quiet);

/// The path of run `index`'s folder below DIR/runs.
std::string runFolder(const std::string& directory, std::size_t index);

}  // namespace coop::study
