// What `coop simulate` writes: trajectory.csv, summary.json and the SVG figures (gnuplot): the
// paper's Fig. 7-14 for the raster task, the task figures in {C} for the others. Every file is
// written under a temporary name and renamed when complete. Same scenario, plant and seed: the same
// bytes in trajectory.csv and the figures; summary.json differs only in its wall_time_s and
// real_time_factor entries.
#pragma once

#include <cstddef>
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

/// The number of columns of trajectory.csv for a scenario with `num_arms` arms.
std::size_t trajectoryCsvColumnCount(int num_arms);

/// One figure `coop simulate` draws.
struct FigureSpec {
  int number;           ///< the paper's figure number (the raster's set); 0 for a task figure
  std::string id;       ///< short name, e.g. "fig7" or "position_C" (report anchors)
  std::string file;     ///< the image file written, e.g. figure07.svg
  std::string caption;  ///< what it shows
};
/// The paper's Fig. 7-14: the raster task's figures.
const std::vector<FigureSpec>& paperFigures();
/// The figures of the other tasks (waypoints, ...), all from the {C} columns of trajectory.csv:
/// the tool position and its reference per axis, the position error on the position axes, the
/// tool force and its reference, the force error on the force axes, the path in the surface
/// plane (^C x, ^C z) and the orientation error e(q_t, q_t^d).
const std::vector<FigureSpec>& taskFigures();
/// The figures drawn for `scenario`: paperFigures() for the raster, taskFigures() otherwise.
const std::vector<FigureSpec>& figuresFor(const ClosedLoopScenario& scenario);
/// Every figure file name of every task (an output directory's set owns them all).
std::vector<std::string> allFigureFiles();

/// Writes every figure of figuresFor(scenario) into `directory` from the CSV `csv_file` (a plain
/// file name in `directory`) with gnuplot. A task figure shows an axis only where the run's
/// selection made it a position axis (position figures) or a force axis (force figures); a
/// figure with no such axis over the whole run is drawn with a note instead of curves. Returns
/// the files written; throws std::runtime_error when gnuplot fails.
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
