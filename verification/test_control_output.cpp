// What `coop simulate` writes: trajectory.csv with the required columns and units, the same
// bytes for the same scenario, plant and seed (CSV and figures), the incomplete marker, and
// the summary's acceptance entries.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "coop/sim/output.hpp"
#include "coop/sim/scenario_sections.hpp"

using namespace coop;
using namespace coop::sim;
namespace fs = std::filesystem;

namespace {

std::string sourceRoot() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind("/verification/"));
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path freshDirectory(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("coop_control_output_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST_CASE("simulate output: columns, determinism, incomplete marker", "[control][output]") {
  const ClosedLoopScenario s =
      loadClosedLoopScenario(sourceRoot() + "/fixtures/paper_peeling.yaml");
  RunOptions o;
  o.duration = 2.5;
  o.noise = true;
  o.seed = 9;
  const RunDescription description{"paper_peeling.yaml"};
  std::vector<fs::path> dirs;
  for (int run = 0; run < 2; ++run) {
    auto plant =
        makePlant(PlantKind::Reduced, s.model, s.simulation.reduced, s.simulation.reference);
    RunResult r = runClosedLoop(s, *plant, o);
    REQUIRE(r.complete);
    const fs::path dir = freshDirectory("run" + std::to_string(run));
    writeTrajectoryCsv((dir / "trajectory.csv").string(), s, r, description);
    bool figures = true;
    try {
      const auto files = writeFigures(dir.string(), "trajectory.csv", s, r);
      CHECK(files.size() == 8);
    } catch (const std::exception& e) {
      WARN("no figures (gnuplot?): " << e.what());
      figures = false;
    }
    const auto summary = summaryJson(s, r, description, {"trajectory.csv"}, "");
    CHECK(summary["seed"] == 9);
    CHECK(summary["noise"] == true);
    CHECK(summary["acceptance"]["applies"] == false);
    CHECK(summary.contains("wall_time_s"));
    if (!figures) dirs.clear();
    dirs.push_back(dir);
  }
  const std::string csv = slurp(dirs.back() / "trajectory.csv");
  // Header row with the required columns, and a units line.
  std::istringstream lines(csv);
  std::string line, header;
  bool units = false;
  while (std::getline(lines, line) && line.rfind("#", 0) == 0)
    units |= line.rfind("# units:", 0) == 0;
  header = line;
  CHECK(units);
  CHECK(header.rfind("t,tool_x,tool_y,tool_z,tool_fx,tool_fy,tool_fz,", 0) == 0);
  for (const char* c : {"ref_fx", "ref_fy", "ref_fz", "meas_fx", "meas_fy", "meas_fz", "tool_ex",
                        "object_qw", "internal_cmd", "internal_meas"})
    CHECK(header.find(c) != std::string::npos);
  // 2.5 s at 100 Hz: 251 rows.
  int rows = 0;
  while (std::getline(lines, line)) ++rows;
  CHECK(rows == 251);
  if (dirs.size() == 2) {
    CHECK(slurp(dirs[0] / "trajectory.csv") == slurp(dirs[1] / "trajectory.csv"));
    for (const FigureSpec& f : paperFigures()) {
      INFO(f.file);
      const std::string a = slurp(dirs[0] / f.file);
      CHECK(!a.empty());
      CHECK(a == slurp(dirs[1] / f.file));
      CHECK(a.find(f.caption) != std::string::npos);
    }
  }
  // An incomplete run says so in the CSV and the summary.
  RunResult stopped;
  stopped.complete = false;
  stopped.failure = "the plant diverged: test";
  const fs::path dir = freshDirectory("stopped");
  writeTrajectoryCsv((dir / "trajectory.csv").string(), s, stopped, description);
  CHECK(slurp(dir / "trajectory.csv").find("# INCOMPLETE: the plant diverged: test") !=
        std::string::npos);
  CHECK(summaryJson(s, stopped, description, {}, "")["complete"] == false);
  CHECK_FALSE(fs::exists(dir / "trajectory.csv.tmp"));
}

TEST_CASE("simulate output: a waypoint task gets the task figures in {C}, axes as selected",
          "[control][output]") {
  ClosedLoopScenario s =
      loadClosedLoopScenario(sourceRoot() + "/fixtures/tasks/floor_press_2arms.yaml");
  REQUIRE(s.task_type == TaskType::Waypoints);
  CHECK(&figuresFor(s) == &taskFigures());
  RunOptions o;
  o.duration = 3.0;  // the approach (position control) and the press (force on ^C y)
  o.noise = false;
  auto draw = [&](const ClosedLoopScenario& scenario, const std::string& name) {
    auto plant = makePlant(PlantKind::Reduced, scenario.model, scenario.simulation.reduced,
                           scenario.simulation.reference);
    const RunResult r = runClosedLoop(scenario, *plant, o);
    REQUIRE(r.complete);
    const fs::path dir = freshDirectory(name);
    writeTrajectoryCsv((dir / "trajectory.csv").string(), scenario, r, RunDescription{name});
    std::vector<std::string> files;
    try {
      files = writeFigures(dir.string(), "trajectory.csv", scenario, r);
    } catch (const std::exception& e) {
      WARN("no figures (gnuplot?): " << e.what());
      return fs::path();
    }
    REQUIRE(files.size() == taskFigures().size());
    for (std::size_t k = 0; k < files.size(); ++k) CHECK(files[k] == taskFigures()[k].file);
    return dir;
  };
  // gnuplot's SVG keeps each curve's key text (enhanced text without ^ and _) in a <title>.
  const fs::path dir = draw(s, "waypoints");
  if (dir.empty()) return;
  const std::string force = slurp(dir / "task_force_C.svg");
  CHECK(force.find("<title>htd (y)</title>") != std::string::npos);  // the force axis
  CHECK(force.find("<title>htd (x)</title>") == std::string::npos);  // position axes: no h_t^d
  CHECK(force.find("<title>htd (z)</title>") == std::string::npos);
  for (const char* c : {"<title>he (x)</title>", "<title>he (y)</title>", "<title>he (z)</title>"})
    CHECK(force.find(c) != std::string::npos);  // the contact force on every axis
  const std::string error = slurp(dir / "task_force_error_C.svg");
  CHECK(error.find("<title>y</title>") != std::string::npos);
  CHECK(error.find("<title>x</title>") == std::string::npos);
  // ^C y is a position axis during the approach, x and z throughout.
  const std::string position = slurp(dir / "task_position_error_C.svg");
  for (const char* c : {"<title>x</title>", "<title>y</title>", "<title>z</title>"})
    CHECK(position.find(c) != std::string::npos);
  CHECK(position.find("no position axis") == std::string::npos);
  CHECK(slurp(dir / "task_path_C.svg").find("<title>tool path</title>") != std::string::npos);

  // Without any force axis the force-error figure says so instead of drawing nothing.
  ClosedLoopScenario free = s;
  free.controller.hic.force_axis = {};
  for (control::WaypointSegment& segment : free.waypoints.segments) {
    segment.force_axes = {};
    segment.wrench.setZero();
  }
  const fs::path free_dir = draw(free, "waypoints_free");
  const std::string free_error = slurp(free_dir / "task_force_error_C.svg");
  CHECK(free_error.find("no force axis in this run") != std::string::npos);
  CHECK(slurp(free_dir / "task_force_C.svg").find("htd (y)") == std::string::npos);
}
