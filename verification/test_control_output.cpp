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
