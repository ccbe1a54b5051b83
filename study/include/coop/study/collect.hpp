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

struct CollectSummary {
  std::size_t runs = 0, finished = 0, succeeded = 0, missing = 0;
  std::vector<std::string> files;  ///< written, relative to DIR
};

/// Merges the finished runs of DIR (missing runs are rows with status `missing`).
CollectSummary collectSweep(const std::string& directory);

}  // namespace coop::study
