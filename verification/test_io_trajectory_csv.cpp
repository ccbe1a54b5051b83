// `coop simulate` on a trajectory task whose CSV file is bad (missing, unsorted, NaN, wrong
// columns, not a regular file): exit 2, one line on stderr naming the CSV file, the line and the
// reason, nothing on stdout, no output directory made.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_io_support.hpp"

#ifndef COOP_BINARY
#error "COOP_BINARY must be defined by the build (verification/CMakeLists.txt)"
#endif

using namespace coop::io::test;
namespace fs = std::filesystem;

TEST_CASE("coop simulate: a bad trajectory CSV exits 2 naming the file and the line",
          "[io][cli][bad-input][trajectory]") {
  ScratchDirectory dir;
  std::ostringstream csv;
  csv << std::ifstream(fixturePath("tasks/trajectory_line_2arms.csv")).rdbuf();
  const std::string good = csv.str();
  YAML::Node root = loadFixtureYaml(fixturePath("tasks/trajectory_line_2arms.yaml"));
  root["task"]["file"] = "bad.csv";  // relative to the scenario file
  const std::string scenario = dir.writeYaml("scenario.yaml", root);
  const std::string bad = (fs::path(dir.path()) / "bad.csv").string();
  auto refused = [&](const std::string& what, const std::string& message) {
    const fs::path out = fs::path(dir.path()) / "out";
    const CommandResult run =
        runCoop({"simulate", scenario, "--out", out.string(), "--duration", "0.1"});
    INFO(what << ": stderr " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(bad + ": " + message));
    CHECK_FALSE(fs::exists(out));
  };
  auto replace = [&good](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return text.replace(at, from.size(), to);
  };
  refused("missing", "cannot open");
  dir.writeText("bad.csv", replace("\n0.2,", "\n0.05,"));  // line 9 before line 8's 0.1 s
  refused("unsorted", "line 9: time not after the previous row's");
  dir.writeText("bad.csv", replace("\n0.2,0,", "\n0.2,NaN,"));
  refused("NaN", "line 9: column 'x': not finite");
  dir.writeText("bad.csv", replace(",force_axes\n", ",selection\n"));
  refused("wrong header", "line 6: unknown column 'selection'");
  dir.writeText("bad.csv", replace("\n0.2,0,", "\n0.2,"));
  refused("a field short", "line 9: 26 fields, the header has 27");
  fs::remove(bad);
  fs::create_directory(bad);
  refused("a directory", "cannot read: is a directory");
}
