// `coop sweep collect DIR`: the runs' summaries merged into DIR/results.csv (one row per run:
// index, parameters, status, success, then the sweep's success entries and metrics) and a
// report, DIR/report.md and DIR/report.html with SVG figures in DIR/figures: the success rate
// and each numeric metric against every swept parameter, and the failure boundary where the
// success rate changes from all to not all along a parameter.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace coop::study {

/// What collectSweep found and wrote.
struct CollectSummary {
  std::size_t runs = 0;            ///< planned runs
  std::size_t finished = 0;        ///< runs with a summary.json
  std::size_t succeeded = 0;       ///< finished runs whose success entries all hold
  std::size_t missing = 0;         ///< runs without a summary.json
  std::vector<std::string> files;  ///< written, relative to DIR
};

/// Merges the finished runs of DIR (missing runs are rows with status `missing`). Throws
/// io::InputError naming the file for a run directory that does not match its plan or a
/// summary.json that is not the planned run's.
CollectSummary collectSweep(const std::string& directory);

}  // namespace coop::study
