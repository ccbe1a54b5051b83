// Sweep files, derived scenarios, run directories and the merged table (coop::study).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "coop/io/scenario.hpp"
#include "coop/io/sha256.hpp"
#include "coop/sim/scenario_sections.hpp"
#include "coop/study/collect.hpp"
#include "coop/study/run_directory.hpp"
#include "coop/study/slurm.hpp"
#include "coop/study/summary_path.hpp"
#include "coop/study/sweep.hpp"
#include "test_io_support.hpp"

namespace coop::study {
namespace {

namespace fs = std::filesystem;
using io::test::requireInputError;
using io::test::ScratchDirectory;

/// A sweep file in `dir` over the paper scenario (copied beside it as base.yaml).
std::string writeSweep(const ScratchDirectory& dir, const std::string& body,
                       const std::string& name = "study.yaml") {
  fs::copy_file(io::test::paperScenarioPath(), fs::path(dir.path()) / "paper.yaml",
                fs::copy_options::overwrite_existing);
  return dir.writeText(name, "base: paper.yaml\nplant: reduced\n" + body);
}

sim::ClosedLoopScenario scenarioOf(const RunSpec& run) {
  return sim::readClosedLoopScenario(io::readScenario(io::YamlValue(run.document, "derived", "")));
}

std::string fileText(const fs::path& path) {
  return io::readInputFile(path.string());
}

// SHA-256 (io/sha256.hpp) is tested against the FIPS 180-4 vectors in test_verify_user.cpp.

TEST_CASE("Key paths: names, list indices, and what is not a key path", "[study]") {
  const std::vector<KeyStep> p = parseKeyPath("arms[0].grasp.position[2]");
  REQUIRE(p.size() == 5);
  CHECK(p[0].name == "arms");
  CHECK(p[1].name.empty());
  CHECK(p[1].index == 0);
  CHECK(p[3].name == "position");
  CHECK(p[4].index == 2);
  CHECK(parseKeyPath("a..b").empty());
  CHECK(parseKeyPath("a[x]").empty());
  CHECK(parseKeyPath("a b").empty());
  CHECK(parseKeyPath("").empty());
}

TEST_CASE("Grid axes change plant and controller, lists, indices and whole numbers", "[study]") {
  ScratchDirectory dir;
  const std::string path =
      writeSweep(dir,
                 "axes:\n"
                 "  - {key: object.mass, change: relative, values: [0.5, 1.1]}\n"
                 "  - {key: noise.seed, range: {from: 3, to: 5}}\n"
                 "  - {key: 'controller.hic.damping[1]', values: [9.5]}\n"
                 "  - {key: 'arms[0].grasp.position[2]', change: add, values: [0.25]}\n"
                 "  - {key: noise.sensor_power, log_grid: {from: 1.0e-6, to: 1.0e-2, count: 3}}\n");
  const Sweep sweep = loadSweep(path);
  REQUIRE(sweep.runCount() == 2 * 3 * 1 * 1 * 3);
  const RunSpec run = deriveRun(sweep, 1 * 9 + 2 * 3 + 1);  // mass x1.1, seed 5, power 1e-4
  const sim::ClosedLoopScenario s = scenarioOf(run);
  CHECK(s.model.object.mass == Approx(11.0).epsilon(1e-15));
  CHECK(s.noise.seed == 5u);
  CHECK(s.controller.hic.damping[1] == 9.5);
  CHECK(s.model.arms[0].grasp.p.z() == 1.25);
  CHECK(s.noise.sensor_power[0] == Approx(1e-4).epsilon(1e-12));
  const std::vector<std::string> cells = parameterCells(sweep, run);
  REQUIRE(cells.size() == 5);
  CHECK(cells[0] == "1.1");
  CHECK(cells[1] == "5");
  // The controller is built from the same model: the plant's mass is the controller's.
  CHECK(run.sha256 == io::sha256Hex(run.text));
  CHECK(deriveRun(sweep, 0).sha256 != run.sha256);
}

TEST_CASE("Random axes: per-component draws from the sweep's seed and the run's index alone",
          "[study]") {
  ScratchDirectory dir;
  const std::string path =
      writeSweep(dir,
                 "seed: 11\nsamples: 2000\naxes:\n"
                 "  - {key: 'arms[0].grasp.position', change: add, normal: {mean: 0, sd: 0.005}}\n"
                 "  - {key: object.mass, change: relative, uniform: {low: 0.8, high: 1.2}}\n",
                 "random.yaml");
  const Sweep sweep = loadSweep(path, "", false);
  REQUIRE(sweep.runCount() == 2000);
  REQUIRE(parameterColumns(sweep).size() == 4);
  double sum = 0.0, sum2 = 0.0, lo = 2.0, hi = 0.0;
  for (std::size_t i = 0; i < sweep.runCount(); ++i) {
    const RunSpec run = deriveRun(sweep, i);
    const sim::ClosedLoopScenario s = scenarioOf(run);
    const double e = s.model.arms[0].grasp.p.x() - 1.0;
    sum += e;
    sum2 += e * e;
    lo = std::min(lo, s.model.object.mass / 10.0);
    hi = std::max(hi, s.model.object.mass / 10.0);
  }
  const double mean = sum / 2000.0, sd = std::sqrt(sum2 / 2000.0 - mean * mean);
  CHECK(std::abs(mean) < 4.0 * 0.005 / std::sqrt(2000.0));
  CHECK(sd == Approx(0.005).epsilon(0.05));
  CHECK(lo >= 0.8);
  CHECK(hi <= 1.2);
  CHECK(lo < 0.81);
  CHECK(hi > 1.19);
  // The same run from a fresh load: the same bytes; the components are drawn apart.
  const RunSpec a = deriveRun(loadSweep(path, "", false), 17), b = deriveRun(sweep, 17);
  CHECK(a.text == b.text);
  const std::vector<std::string> cells = parameterCells(sweep, a);
  CHECK(cells[0] != cells[1]);
}

TEST_CASE("Bad sweep files name the file and the key", "[study]") {
  ScratchDirectory dir;
  struct Case {
    std::string body, key, reason;
  };
  const std::vector<Case> cases = {
      {"axes:\n  - {key: object.mas, values: [1]}\n", "axes[0].key", "has no key 'object.mas'"},
      {"axes:\n  - {key: 'arms[5].grasp', values: [1]}\n", "axes[0].key", "has 3 entries"},
      {"axes:\n  - {key: object.mass, values: []}\n", "axes[0].values", "empty grid"},
      {"axes:\n  - {key: object.mass, log_grid: {from: 1, to: 2, count: 0}}\n",
       "axes[0].log_grid.count", "empty grid"},
      {"axes:\n  - {key: noise.seed, range: {from: 5, to: 1}}\n", "axes[0].range.to", "empty grid"},
      {"axes:\n  - {key: object.mass, normal: {mean: 1, sd: 0}}\n", "axes[0].normal.sd",
       "invalid distribution"},
      {"axes:\n  - {key: object.mass, uniform: {low: 2, high: 1}}\n", "axes[0].uniform.high",
       "invalid distribution"},
      {"axes:\n  - {key: object.mass, log_uniform: {low: 0, high: 1}}\n", "axes[0].log_uniform.low",
       "invalid distribution"},
      {"axes:\n  - {key: controller.load_distribution, change: add, values: [1]}\n", "axes[0].key",
       "needs a number"},
      {"axes:\n  - {key: object.mass, change: relative, values: [-1]}\n", "run 0: object.mass",
       "must be positive"},
      {"metrics: [rms.nothing]\n", "metrics[0]", "summary.json has no entry"},
      {"success: [rms.y_error_m]\n", "success[0]", "not a true/false"},
      {"set: {object.colour: red}\n", "set.object.colour", "has no key"},
      {"axez: []\n", "axez", "unknown key"}};
  for (const Case& c : cases) {
    const std::string path = writeSweep(dir, c.body, "bad.yaml");
    INFO(c.body);
    const io::InputError e = requireInputError([&] { loadSweep(path); });
    CHECK(e.file() == path);
    CHECK(e.key() == c.key);
    CHECK_THAT(e.reason(), Catch::Matchers::Contains(c.reason));
  }
  const io::InputError shard = requireInputError([] { parseShard("3/3", "--shard"); });
  CHECK(shard.file() == "--shard");
  CHECK_THAT(shard.reason(), Catch::Matchers::Contains("out of range"));
  CHECK_NOTHROW(parseShard("2/3", "--shard"));
  requireInputError([] { parseShard("1/0", "--shard"); });
  requireInputError([] { parseShard("-1/2", "--shard"); });
}

TEST_CASE(
    "Run directories: the same bytes with threads, shards or after a restart, and a different "
    "sweep is refused",
    "[study]") {
  ScratchDirectory dir;
  const std::string body =
      "duration: 3\nset: {noise.enabled: true, noise.disturbance_power: 0.0}\n"
      "metrics: [rms.y_error_m, rms.force_error_x_N, acceptance.checks.path_z_step.value]\n"
      "success: [acceptance.checks.y_settling_time.pass]\n"
      "axes:\n  - {key: noise.seed, range: {from: 1, to: 3}}\n"
      "  - {key: noise.sensor_power, values: [1.0e-6, 0.2]}\n";
  const std::string path = writeSweep(dir, body);
  const std::string one = dir.path() + "/one", sharded = dir.path() + "/sharded";
  std::size_t runs = 0;
  REQUIRE(planSweep(path, one, runs));
  REQUIRE(runs == 6);
  REQUIRE(planSweep(path, sharded, runs));
  CHECK_FALSE(planSweep(path, one, runs));  // the same sweep: left as it is
  CHECK(fileText(fs::path(one) / "plan.tsv") == fileText(fs::path(sharded) / "plan.tsv"));

  const RunStatistics s = runSweep(one, 2, Shard{});
  CHECK(s.ran == 6);
  CHECK(runSweep(one, 2, Shard{}).skipped == 6);      // finished runs are skipped
  CHECK(runSweep(sharded, 1, Shard{1, 4}).ran == 2);  // runs 1 and 5
  for (std::size_t i : {0, 2, 3}) runSweep(sharded, 1, Shard{i, 4});
  for (std::size_t i = 0; i < 6; ++i) {
    INFO("run " << i);
    CHECK(fileText(fs::path(runFolder(one, i)) / "summary.json") ==
          fileText(fs::path(runFolder(sharded, i)) / "summary.json"));
  }
  // A restarted run: delete one result and run again; the same bytes come back.
  const fs::path summary3 = fs::path(runFolder(one, 3)) / "summary.json";
  const std::string before = fileText(summary3);
  fs::remove(summary3);
  CHECK(runSweep(one, 2, Shard{}).ran == 1);
  CHECK(fileText(summary3) == before);

  const CollectSummary c = collectSweep(one);
  CHECK(c.runs == 6);
  CHECK(c.finished == 6);
  CHECK(c.missing == 0);
  CHECK(fileText(fs::path(one) / "results.csv") ==
        (collectSweep(sharded), fileText(fs::path(sharded) / "results.csv")));
  std::istringstream csv(fileText(fs::path(one) / "results.csv"));
  std::string header;
  std::getline(csv, header);
  CHECK(header ==
        "index,noise.seed,noise.sensor_power,status,success,acceptance.checks.y_settling_time.pass,"
        "rms.y_error_m,rms.force_error_x_N,acceptance.checks.path_z_step.value");
  // Noise power 0.2 shakes the 3 s plunge far more than 1e-6 does.
  const auto summary = [&](std::size_t i) {
    return nlohmann::ordered_json::parse(fileText(fs::path(runFolder(one, i)) / "summary.json"));
  };
  CHECK(summary(1)["rms"]["force_error_x_N"].get<double>() >
        100.0 * summary(0)["rms"]["force_error_x_N"].get<double>());

  // Another sweep into the same directory: refused, nothing overwritten.
  const std::string other = writeSweep(dir, body + "samples: 2\n", "other.yaml");
  const std::string plan_before = fileText(fs::path(one) / "plan.tsv");
  const io::InputError e = requireInputError([&] { planSweep(other, one, runs); });
  CHECK(e.file() == (fs::path(one) / "plan.tsv").string());
  CHECK(e.key() == "sweep_sha256");
  CHECK(fileText(fs::path(one) / "plan.tsv") == plan_before);
  // An edited sweep copy: refused by run and collect.
  std::ofstream(fs::path(one) / "sweep.yaml", std::ios::app) << "# edited\n";
  requireInputError([&] { runSweep(one, 1, Shard{}); });
  requireInputError([&] { collectSweep(one); });
}

TEST_CASE(
    "A trajectory base: its CSV is found beside the base, copied into the run directory and "
    "covered by each run's SHA-256",
    "[study]") {
  ScratchDirectory dir;
  // The base and its CSV in a folder of their own, the sweep file elsewhere: neither the
  // sweep's folder nor the current directory holds the CSV.
  const fs::path data = fs::path(dir.path()) / "data";
  fs::create_directories(data);
  for (const char* name : {"trajectory_line_2arms.yaml", "trajectory_line_2arms.csv"})
    fs::copy_file(io::test::fixturePath(std::string("tasks/") + name), data / name);
  fs::create_directories(fs::path(dir.path()) / "study");
  const std::string path =
      dir.writeText("study/sweep.yaml",
                    "base: ../data/trajectory_line_2arms.yaml\nduration: 0.05\n"
                    "axes:\n  - {key: object.mass, change: relative, values: [1.0, 1.1]}\n");
  const Sweep sweep = loadSweep(path);
  CHECK(sweep.trajectory_file == (data / "trajectory_line_2arms.csv").string());
  const RunSpec run = deriveRun(sweep, 0);
  const std::string csv = fileText(data / "trajectory_line_2arms.csv");
  CHECK(run.sha256 == io::sha256Hex(run.text + csv));
  CHECK(run.sha256 != io::sha256Hex(run.text));
  CHECK(run.text.find("file: trajectory_line_2arms.csv") != std::string::npos);

  const std::string out = dir.path() + "/runs";
  std::size_t runs = 0;
  REQUIRE(planSweep(path, out, runs));
  CHECK(fileText(fs::path(out) / "base_trajectory.csv") == csv);
  const std::string run1_sha256 = deriveRun(sweep, 1).sha256;
  // The original CSV moved away: the run directory's copy is what the runs read.
  fs::rename(data / "trajectory_line_2arms.csv", data / "moved.csv");
  CHECK(runSweep(out, 1, Shard{}).ran == 2);
  const auto summary =
      nlohmann::ordered_json::parse(fileText(fs::path(runFolder(out, 1)) / "summary.json"));
  CHECK(summary["complete"].get<bool>());
  CHECK(summary["sweep_run"]["scenario_sha256"].get<std::string>() == run1_sha256);
  // An edited copy: every run's SHA-256 differs from the plan's, refused.
  fs::remove(fs::path(runFolder(out, 0)) / "summary.json");
  std::ofstream(fs::path(out) / "base_trajectory.csv", std::ios::app) << "# edited\n";
  const io::InputError edited = requireInputError([&] { runSweep(out, 1, Shard{}); });
  CHECK(edited.reason().find("differs from the plan's") != std::string::npos);

  // task.file cannot be swept or set.
  fs::rename(data / "moved.csv", data / "trajectory_line_2arms.csv");
  const std::string set_file =
      dir.writeText("study/set_file.yaml",
                    "base: ../data/trajectory_line_2arms.yaml\nset: {task.file: other.csv}\n");
  const io::InputError e = requireInputError([&] { loadSweep(set_file); });
  CHECK(e.key() == "run 0: task.file");
}

TEST_CASE("Slurm scripts: an array of K shards and a collection after it", "[study][slurm]") {
  ScratchDirectory dir;
  const std::string path =
      writeSweep(dir, "duration: 1\naxes:\n  - {key: noise.seed, range: {from: 1, to: 5}}\n");
  std::size_t runs = 0;
  planSweep(path, dir.path() + "/run dir", runs);
  SlurmOptions o;
  o.array_size = 3;
  o.partition = "debug";
  o.time = "00:05:00";
  o.coop_binary = "/opt/it's/coop";
  const std::vector<std::string> files = writeSlurmScripts(dir.path() + "/run dir", o);
  REQUIRE(files.size() == 3);
  const std::string array = fileText(files[0]);
  CHECK_THAT(array, Catch::Matchers::Contains("#SBATCH --array=0-2\n"));
  CHECK_THAT(array, Catch::Matchers::Contains("#SBATCH --partition=debug\n"));
  CHECK_THAT(array, Catch::Matchers::Contains("#SBATCH --time=00:05:00\n"));
  CHECK_THAT(array, Catch::Matchers::Contains("'/opt/it'\\''s/coop' sweep run '"));
  CHECK_THAT(array, Catch::Matchers::Contains("--shard \"$SLURM_ARRAY_TASK_ID/3\""));
  CHECK_THAT(fileText(files[2]), Catch::Matchers::Contains("--dependency=afterok:\"$array\""));
  for (const std::string time : {"90", "30:15", "2-12", "2-12:30", "1-00:00:59", "UNLIMITED"}) {
    o.time = time;
    CHECK_THAT(fileText(writeSlurmScripts(dir.path() + "/run dir", o)[0]),
               Catch::Matchers::Contains("#SBATCH --time=" + time + "\n"));
  }
  o.time = "00:60:00";  // the CLI test (test_io_hostile.cpp) has the other refusals
  requireInputError([&] { writeSlurmScripts(dir.path() + "/run dir", o); });
  o.time = "";
  o.partition = "a b";
  requireInputError([&] { writeSlurmScripts(dir.path() + "/run dir", o); });
}

TEST_CASE("Summary key paths: objects, list indices and named list entries", "[study]") {
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(
      R"({"a": {"b": [1, 2]}, "checks": [{"name": "x", "pass": true}, {"name": "y", "pass": false}]})");
  REQUIRE(findInSummary(j, "a.b[1]"));
  CHECK(*findInSummary(j, "a.b[1]") == 2);
  CHECK(*findInSummary(j, "checks.y.pass") == false);
  CHECK(*findInSummary(j, "checks[0].pass") == true);
  CHECK(findInSummary(j, "checks.z.pass") == nullptr);
  CHECK(findInSummary(j, "a.c") == nullptr);
}

}  // namespace
}  // namespace coop::study
