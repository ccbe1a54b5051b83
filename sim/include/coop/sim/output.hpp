// What `coop simulate` writes: trajectory.csv, summary.json and the SVG figures of
// the paper's Fig. 7-14 (gnuplot). Every file is written under a temporary name and renamed
// when complete. Same scenario, plant and seed: the same bytes in trajectory.csv and the
// figures; summary.json differs only in its wall_time_s and real_time_factor entries.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coop/io/safe_write.hpp"
#include "coop/sim/simulation.hpp"

namespace coop::sim {

/// Identifies the run in the files' headers.
struct RunDescription {
  std::string scenario_path;  ///< as the user gave it
};

/// trajectory.csv: `#` comment lines (run description, incomplete marker, units), a header
/// row of column names, one row per output sample.
void writeTrajectoryCsv(const std::string& path, const ClosedLoopScenario& scenario,
                        const RunResult& result, const RunDescription& description);

/// The paper's figures: number, file name, caption.
struct FigureSpec {
  int number;           ///< the paper's figure number
  std::string file;     ///< the image file written, e.g. figure07.svg
  std::string caption;  ///< what it shows
};
/// The figures `coop simulate` draws (Fig. 7-14 of the paper), in order.
const std::vector<FigureSpec>& paperFigures();

/// Writes every figure of paperFigures() into `directory` from the CSV at `csv_path` with
/// gnuplot. Returns the files written; throws std::runtime_error when gnuplot fails.
std::vector<std::string> writeFigures(const std::string& directory, const std::string& csv_file,
                                      const ClosedLoopScenario& scenario, const RunResult& result);

/// summary.json content.
nlohmann::ordered_json summaryJson(const ClosedLoopScenario& scenario, const RunResult& result,
                                   const RunDescription& description,
                                   const std::vector<std::string>& files,
                                   const std::string& figure_error);

/// Writes text to path through an exclusive temporary file and a rename (coop/io/safe_write.hpp).
using io::writeFileAtomically;

}  // namespace coop::sim
