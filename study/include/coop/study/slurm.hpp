// `coop sweep slurm DIR`: Slurm job scripts for a planned run directory, in DIR/slurm:
//   array.sbatch    a job array of K tasks; task I runs `coop sweep run DIR --shard I/K`
//   collect.sbatch  `coop sweep collect DIR`
//   submit.sh       submits the array, then the collection with --dependency=afterok on it
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace coop::study {

/// The job scripts' settings (`coop sweep slurm` options).
struct SlurmOptions {
  std::size_t array_size = 16;  ///< K (capped at the number of runs)
  std::string partition;        ///< empty: the cluster's default
  std::string time;             ///< per array task, e.g. 00:30:00 (empty: the default)
  std::string coop_binary;      ///< absolute path of the coop executable to run
};

/// Writes the scripts; returns their paths. Throws io::InputError for an option Slurm would
/// misread (naming the option).
std::vector<std::string> writeSlurmScripts(const std::string& directory, SlurmOptions options);

/// `text` in single quotes for a POSIX shell.
std::string shellQuoted(const std::string& text);

}  // namespace coop::study
