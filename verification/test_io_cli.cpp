// `coop eval` through the binary: the JSON it prints equals the library's evaluation
// of the same files, the paper's start is an equilibrium, and bad input exits 2 with one line on
// stderr and nothing on stdout.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "coop/model/cooperative.hpp"
#include "test_io_support.hpp"

#ifndef COOP_BINARY
#error "COOP_BINARY must be defined by the build (verification/CMakeLists.txt)"
#endif

using namespace coop;
using namespace coop::io;
using namespace coop::io::test;

namespace {

std::string readWholeFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

CommandResult runEval(const std::string& scenario, const std::string& state) {
  return runCoop({"eval", scenario, "--state", state});
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> matrixFromJson(const nlohmann::json& rows) {
  REQUIRE(rows.is_array());
  REQUIRE(rows.size() == static_cast<std::size_t>(Rows));
  Eigen::Matrix<double, Rows, Cols> m;
  for (int r = 0; r < Rows; ++r) {
    REQUIRE(rows[r].size() == static_cast<std::size_t>(Cols));
    for (int c = 0; c < Cols; ++c) m(r, c) = rows[r][c].get<double>();
  }
  return m;
}

Vec6 vec6FromJson(const nlohmann::json& list) {
  REQUIRE(list.is_array());
  REQUIRE(list.size() == 6);
  Vec6 v;
  for (int i = 0; i < 6; ++i) v[i] = list[i].get<double>();
  return v;
}

std::size_t countLines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

}  // namespace

TEST_CASE("coop eval prints the library's reduced model for the paper's moving state",
          "[io][cli]") {
  const CommandResult run = runEval(paperScenarioPath(), paperMovingStatePath());
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.empty());
  const nlohmann::json document = nlohmann::json::parse(run.out);

  // The same evaluation through the library.
  const Scenario scenario = loadScenario(paperScenarioPath());
  const EvalState state = loadState(paperMovingStatePath(), scenario.model);
  const CooperativeModel& model = scenario.model;
  CooperativeData data(model);
  const Vec6 acceleration = forwardDynamics(model, data, state.object, state.input);
  computeCoriolisMatrixAsPrinted(model, data, state.object);
  const double storage = computeStorageFunction(model, data, state.object);

  CHECK(document.at("arms").get<int>() == 3);
  const nlohmann::json& reduced = document.at("reduced");
  // Printed round-trippably, so equal to the last bit.
  CHECK(vec6FromJson(reduced.at("acceleration")) == acceleration);
  CHECK(acceleration.norm() > 0.1);  // a moving state: every term contributes
  CHECK((matrixFromJson<6, 6>(reduced.at("H")) == data.H));
  CHECK((matrixFromJson<6, 6>(reduced.at("C")) == data.C));
  CHECK((matrixFromJson<6, 6>(reduced.at("C_paper")) == data.C_as_printed));
  CHECK((matrixFromJson<6, 6>(reduced.at("D")) == data.D));
  CHECK((matrixFromJson<6, 6>(reduced.at("K")) == data.K));
  CHECK(vec6FromJson(reduced.at("h_xd")) == data.h_xd);
  CHECK(vec6FromJson(reduced.at("h_r")) == data.h_r);
  CHECK(vec6FromJson(reduced.at("h_od")) == data.h_od);
  CHECK(vec6FromJson(reduced.at("h_g")) == data.h_g);
  CHECK(reduced.at("storage").get<double>() == storage);
  const nlohmann::json& grasp_wrenches = reduced.at("grasp_wrenches");
  REQUIRE(grasp_wrenches.size() == 3);
  for (int i = 0; i < 3; ++i) CHECK(vec6FromJson(grasp_wrenches[i]) == data.arms[i].grasp_wrench);
  // "C" and "C_paper" are different matrices with the same C xd (isotropic J_i).
  const Vec6& xd = state.object.twist;
  CHECK((data.C - data.C_as_printed).cwiseAbs().maxCoeff() > 1e-3);
  CHECK((data.C * xd - data.C_as_printed * xd).norm() < 1e-12 * (1.0 + (data.C * xd).norm()));
  CHECK(reduced.size() == 12);  // exactly the members of the eval document
}

TEST_CASE("coop eval prints the Simbody reference beside the reduced model, and they agree",
          "[io][cli][reference]") {
  const CommandResult run = runEval(paperScenarioPath(), paperMovingStatePath());
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json document = nlohmann::json::parse(run.out);
  CHECK(document.size() == 3);  // arms, reduced, reference
  const nlohmann::json& reduced = document.at("reduced");
  const nlohmann::json& reference = document.at("reference");
  CHECK(reference.size() == 3);  // acceleration, grasp_wrenches, constraint_error
  const Vec6 a_reduced = vec6FromJson(reduced.at("acceleration"));
  const Vec6 a_reference = vec6FromJson(reference.at("acceleration"));
  CHECK((a_reference - a_reduced).norm() <= 1e-9 * a_reduced.norm());
  REQUIRE(reference.at("grasp_wrenches").size() == 3);
  for (int i = 0; i < 3; ++i) {
    const Vec6 h_reduced = vec6FromJson(reduced.at("grasp_wrenches")[i]);
    const Vec6 h_reference = vec6FromJson(reference.at("grasp_wrenches")[i]);
    CHECK((h_reference - h_reduced).norm() <= 1e-8 * h_reduced.norm());
  }
  const double constraint_error = reference.at("constraint_error").get<double>();
  CHECK(constraint_error >= 0.0);
  CHECK(constraint_error < 1e-10);
}

TEST_CASE("coop eval: an inertia that no rigid body has is refused with exit 2",
          "[io][cli][bad-input][reference]") {
  // SPD, so the reduced model accepts it, but the principal moments (0.1, 0.1, 5) violate the
  // triangle inequality, so the Simbody reference cannot represent the EE body.
  ScratchDirectory dir;
  YAML::Node root = loadFixtureYaml(paperScenarioPath());
  YAML::Node diagonal;
  diagonal.push_back(0.1);
  diagonal.push_back(0.1);
  diagonal.push_back(5.0);
  root["arms"][2]["impedance"]["inertia"] = diagonal;
  const std::string bad = dir.writeYaml("nonphysical.yaml", root);
  const CommandResult run = runEval(bad, paperMovingStatePath());
  CHECK(run.exit_code == 2);
  CHECK(run.out.empty());
  CHECK(countLines(run.err) == 1);
  CHECK_THAT(run.err, Catch::Matchers::Contains(bad + ": arms[2].impedance.inertia"));
}

TEST_CASE("coop eval: the paper's start is an equilibrium", "[io][cli]") {
  // At rest on the desired pose, the arms' h_i^d = [0, 0, 32.7, 0, 0, 0] carry m_o g = 98.1 N
  // and the grasp points of Eq. 33 sum to (0, 0, 3), parallel to the forces: no net force or
  // moment, so xdd_o = 0 and each grasp wrench is its h_i^d.
  const CommandResult run = runEval(paperScenarioPath(), paperStartStatePath());
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  const nlohmann::json reduced = nlohmann::json::parse(run.out).at("reduced");
  CHECK(vec6FromJson(reduced.at("acceleration")).cwiseAbs().maxCoeff() < 1e-12);
  Vec6 carried;
  carried << 0, 0, 32.7, 0, 0, 0;
  for (const nlohmann::json& h : reduced.at("grasp_wrenches")) {
    CHECK((vec6FromJson(h) - carried).cwiseAbs().maxCoeff() < 1e-12);
  }
  // V = x_o^T h_g = p_o . (-m_o g) = -2 * 98.1 at rest on the desired pose (Eq. 27).
  CHECK(std::abs(reduced.at("storage").get<double>() - (-2.0 * 98.1)) < 1e-12);
}

TEST_CASE("coop eval: bad input exits 2 with one line on stderr and nothing on stdout",
          "[io][cli][bad-input]") {
  ScratchDirectory dir;
  SECTION("a negative stiffness in the scenario") {
    YAML::Node root = loadFixtureYaml(paperScenarioPath());
    root["arms"][1]["impedance"]["stiffness"] = -2.3;
    const std::string bad = dir.writeYaml("bad_scenario.yaml", root);
    const CommandResult run = runEval(bad, paperMovingStatePath());
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(bad + ": arms[1].impedance.stiffness: must be "
                                                        "positive semi-definite"));
  }
  SECTION("a wrench count that does not match the arms") {
    YAML::Node root = loadFixtureYaml(paperMovingStatePath());
    root["arm_wrenches"].remove(0);
    const std::string bad = dir.writeYaml("bad_state.yaml", root);
    const CommandResult run = runEval(paperScenarioPath(), bad);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(bad + ": arm_wrenches: expected a list of 3"));
  }
  SECTION("a file that does not exist") {
    const std::string missing = dir.path() + "/missing.yaml";
    const CommandResult run = runEval(missing, paperMovingStatePath());
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(missing + ": cannot open"));
  }
  SECTION("a YAML syntax error") {
    const std::string broken = dir.writeText("broken.yaml", "object: {mass: [10\n");
    const CommandResult run = runEval(broken, paperMovingStatePath());
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(broken + ": line "));
  }
  SECTION("a command line without --state is a usage error") {
    const CommandResult run = runCoop({"eval", paperScenarioPath()});
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK_THAT(run.err, Catch::Matchers::Contains("--state"));
  }
}

TEST_CASE("CLI: coop golden refuses a missing golden set and fails on a changed value",
          "[io][cli][golden]") {
  ScratchDirectory dir;
  const CommandResult missing = runCoop({"golden", "--dir", dir.path() + "/none"});
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("manifest.json") != std::string::npos);

  // A copy of the golden set (with the scenario its manifest names relative to itself) with one
  // position moved by 5e-9 m (tolerance 1e-9 m).
  const std::string copy = dir.path() + "/golden";
  std::filesystem::copy(std::string(COOP_FIXTURES_DIR) + "/golden", copy);
  std::filesystem::copy(paperScenarioPath(), dir.path() + "/paper_peeling.yaml");
  const std::string csv = copy + "/random_n1_smooth.csv";
  std::istringstream lines(readWholeFile(csv));
  std::string line, text;
  int data_row = -2;  // the header row counts as -1, the first data row (t = 0) as 0
  while (std::getline(lines, line)) {
    if (!line.empty() && line[0] != '#' && ++data_row == 30) {
      const auto first = line.find(','), second = line.find(',', first + 1);
      const double p_x = std::stod(line.substr(first + 1, second - first - 1)) + 5e-9;
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.17g", p_x);
      line = line.substr(0, first + 1) + buffer + line.substr(second);
    }
    text += line + "\n";
  }
  std::ofstream(csv) << text;
  const CommandResult changed = runCoop({"golden", "--quick", "--dir", copy});
  CHECK(changed.exit_code == 1);
  CHECK(changed.out.find("random_n1_smooth.csv        p_x") != std::string::npos);
  CHECK(changed.out.find("ABOVE TOLERANCE") != std::string::npos);
  CHECK(changed.err.find("1 case(s) above tolerance") != std::string::npos);
}

namespace {

/// The scenario text with the object's mass 4.0 kg made 0.1 % heavier.
std::string heavierObject(std::string text) {
  const std::string line = "\n  mass: 4.0\n";
  const auto at = text.find(line);
  REQUIRE(at != std::string::npos);
  return text.replace(at, line.size(), "\n  mass: 4.004\n");
}

}  // namespace

TEST_CASE("CLI: coop golden record, check, update on a user's scenario", "[io][cli][golden]") {
  ScratchDirectory dir;
  const std::string scenario = dir.path() + "/two_arms.yaml";
  const std::string original = readWholeFile(fixturePath("verify/two_arms.yaml"));
  std::ofstream(scenario) << original;
  const std::string golden = dir.path() + "/golden";
  const std::vector<std::string> record = {"golden", "record",  scenario,  "--dir",
                                           golden,   "--plant", "reduced", "--duration",
                                           "3",      "--rate",  "20"};
  const CommandResult recorded = runCoop(record);
  INFO(recorded.out << recorded.err);
  REQUIRE(recorded.exit_code == 0);
  CHECK(recorded.out.find("added two_arms") != std::string::npos);
  // A second case from the same file under another name, with its own tolerances.
  std::vector<std::string> second = record;
  second.insert(second.end(), {"--name", "second", "--tolerance", "position=2e-9"});
  REQUIRE(runCoop(second).exit_code == 0);
  const std::string manifest = readWholeFile(golden + "/manifest.json");
  CHECK(manifest.find("\"scenario\": \"../two_arms.yaml\"") != std::string::npos);
  CHECK(manifest.find("\"position\": 2e-09") != std::string::npos);

  const CommandResult checked = runCoop({"golden", "check", golden, "--json"});
  INFO(checked.out << checked.err);
  CHECK(checked.exit_code == 0);
  CHECK(checked.out.find("\"verdict\": \"pass\"") != std::string::npos);
  CHECK(checked.out.find("\"name\": \"golden:second\"") != std::string::npos);

  // The whole directory moved elsewhere with its scenario: still checks.
  const std::string moved = dir.path() + "/moved";
  std::filesystem::create_directories(moved);
  std::filesystem::copy(golden, moved + "/golden");
  std::filesystem::copy(scenario, moved + "/two_arms.yaml");
  CHECK(runCoop({"golden", "check", moved + "/golden"}).exit_code == 0);

  // The same system with a 0.1 % heavier object, recorded as its own case; its CSV put in
  // place of two_arms.csv: check fails (exit 1), naming the columns and the first time above
  // tolerance, and only that case.
  const std::string heavy = dir.path() + "/heavy.yaml";
  std::ofstream(heavy) << heavierObject(original);
  REQUIRE(runCoop({"golden", "record", heavy, "--dir", golden, "--plant", "reduced", "--duration",
                   "3", "--rate", "20"})
              .exit_code == 0);
  std::filesystem::copy_file(golden + "/heavy.csv", golden + "/two_arms.csv",
                             std::filesystem::copy_options::overwrite_existing);
  const CommandResult regression = runCoop({"golden", "check", golden});
  INFO(regression.out << regression.err);
  CHECK(regression.exit_code == 1);
  // Every line above tolerance names the case's file and a column; no other case's line is.
  std::istringstream lines(regression.out);
  int above = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("ABOVE TOLERANCE") == std::string::npos) continue;
    ++above;
    CHECK(line.rfind("  two_arms.csv ", 0) == 0);
  }
  CHECK(above > 0);
  CHECK(regression.out.find("REGRESSION: first above tolerance: ") != std::string::npos);
  CHECK(regression.err.find("1 case(s) above tolerance, 0 case(s) with a changed") !=
        std::string::npos);

  // update re-records that case in place and keeps the others.
  const CommandResult updated = runCoop({"golden", "update", golden, "--case", "two_arms"});
  INFO(updated.out << updated.err);
  CHECK(updated.exit_code == 0);
  CHECK(updated.out.find("updated 1 of 3 case(s)") != std::string::npos);
  const std::string after = readWholeFile(golden + "/manifest.json");
  for (const char* name : {"two_arms", "second", "heavy"})
    CHECK(after.find(std::string("\"name\": \"") + name + "\"") != std::string::npos);
  CHECK(runCoop({"golden", "check", golden}).exit_code == 0);

  // An edited scenario file: its cases are reported as changed, not compared (exit 1).
  std::ofstream(scenario) << heavierObject(original);
  const std::string junit = dir.path() + "/golden.xml";
  const CommandResult changed = runCoop({"golden", "check", golden, "--junit", junit});
  INFO(changed.out << changed.err);
  CHECK(changed.exit_code == 1);
  CHECK(changed.out.find("two_arms: CHANGED scenario") != std::string::npos);
  CHECK(changed.out.find("second: CHANGED scenario") != std::string::npos);
  CHECK(changed.err.find("0 case(s) above tolerance, 2 case(s) with a changed scenario file") !=
        std::string::npos);
  const std::string xml = readWholeFile(junit);
  CHECK(xml.find("<testcase classname=\"coop\" name=\"golden:two_arms\"") != std::string::npos);
  CHECK(xml.find("failures=\"2\"") != std::string::npos);
}

TEST_CASE("CLI: coop golden: an edited trajectory CSV is a changed scenario", "[io][cli][golden]") {
  ScratchDirectory dir;
  const std::string scenario = dir.path() + "/trajectory_line_2arms.yaml";
  const std::string csv_path = dir.path() + "/trajectory_line_2arms.csv";
  std::filesystem::copy(fixturePath("tasks/trajectory_line_2arms.yaml"), scenario);
  std::filesystem::copy(fixturePath("tasks/trajectory_line_2arms.csv"), csv_path);
  const std::string golden = dir.path() + "/golden";
  const CommandResult recorded = runCoop(
      {"golden", "record", scenario, "--dir", golden, "--plant", "reduced", "--duration", "1"});
  INFO(recorded.out << recorded.err);
  REQUIRE(recorded.exit_code == 0);
  REQUIRE(runCoop({"golden", "check", golden}).exit_code == 0);
  // One reference value of the CSV changed, the scenario file itself not.
  std::string csv = readWholeFile(csv_path);
  const std::string row = "\n0.5,0,-0.00225,";
  REQUIRE(csv.find(row) != std::string::npos);
  csv.replace(csv.find(row), row.size(), "\n0.5,0,-0.00235,");
  std::ofstream(csv_path) << csv;
  const CommandResult changed = runCoop({"golden", "check", golden});
  INFO(changed.out << changed.err);
  CHECK(changed.exit_code == 1);
  CHECK(changed.out.find("trajectory_line_2arms: CHANGED scenario") != std::string::npos);
  // update re-records it with the new inputs' SHA-256: check passes again.
  REQUIRE(runCoop({"golden", "update", golden}).exit_code == 0);
  CHECK(runCoop({"golden", "check", golden}).exit_code == 0);
}

TEST_CASE("CLI: coop golden and coop verify refuse bad input with one line, exit 2",
          "[io][cli][golden]") {
  ScratchDirectory dir;
  const std::string golden = dir.path() + "/golden";
  const std::string scenario = dir.path() + "/two_arms.yaml";
  std::filesystem::copy(fixturePath("verify/two_arms.yaml"), scenario);
  REQUIRE(runCoop({"golden", "record", scenario, "--dir", golden, "--plant", "reduced",
                   "--duration", "1"})
              .exit_code == 0);
  const std::string manifest = readWholeFile(golden + "/manifest.json");
  const std::string csv = readWholeFile(golden + "/two_arms.csv");
  auto refused = [](const CommandResult& run, const std::string& file, const std::string& reason) {
    INFO(run.out << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK(run.err.find(file) != std::string::npos);
    CHECK(run.err.find(reason) != std::string::npos);
  };
  refused(runCoop({"golden", "record", dir.path(), "--dir", golden}), dir.path(), "is not a file");
  refused(runCoop({"verify", "--quick", dir.path() + "/none.yaml"}), dir.path() + "/none.yaml",
          "is not a file");
  refused(runCoop({"golden", "check", dir.path()}), dir.path() + "/manifest.json",
          "not a golden directory");
  refused(runCoop({"golden", "update", golden, "--case", "nothing"}), "manifest.json",
          "nothing: no such case");
  refused(runCoop({"golden", "record", scenario, "--dir", golden, "--tolerance", "speed=1"}),
          "--tolerance", "GROUP=VALUE");
  std::filesystem::remove(golden + "/two_arms.csv");
  refused(runCoop({"golden", "check", golden}), golden + "/two_arms.csv", "missing");
  {
    std::string wrong_header = csv;
    wrong_header.replace(wrong_header.find("t,tool_x"), 8, "t,tool_q");
    std::ofstream(golden + "/two_arms.csv") << wrong_header;
    refused(runCoop({"golden", "check", golden}), golden + "/two_arms.csv",
            "column tool_q where the manifest has tool_x");
    std::ofstream(golden + "/two_arms.csv") << csv.substr(0, csv.size() - 20);
    refused(runCoop({"golden", "check", golden}), golden + "/two_arms.csv", "truncated");
    // Each guard alone: a last row without its line end, and a short row inside the file.
    std::ofstream(golden + "/two_arms.csv") << csv.substr(0, csv.size() - 1);
    refused(runCoop({"golden", "check", golden}), golden + "/two_arms.csv",
            "truncated: the last row has no line end");
    std::string short_row = csv;
    const std::size_t second_row = short_row.find('\n', short_row.find("t,tool_x")) + 1;
    short_row.erase(second_row, short_row.find(',', second_row) + 1 - second_row);
    std::ofstream(golden + "/two_arms.csv") << short_row;
    refused(runCoop({"golden", "check", golden}), golden + "/two_arms.csv", "(truncated row?)");
  }
  // A refused update or record leaves every file as it was.
  std::ofstream(golden + "/two_arms.csv") << csv;
  CHECK(readWholeFile(golden + "/manifest.json") == manifest);
  CHECK(readWholeFile(golden + "/two_arms.csv") == csv);
}

TEST_CASE("CLI: coop --version prints the version and the configure-time revision", "[io][cli]") {
  const CommandResult run = runCoop({"--version"});
  CHECK(run.exit_code == 0);
  CHECK(run.err.empty());
  CHECK(countLines(run.out) == 1);
  CHECK_THAT(run.out, Catch::Matchers::Matches("coop [0-9]+\\.[0-9]+\\.[0-9]+ \\(revision "
                                               "([0-9a-f]{4,40}|unknown)\\)\n"));
}

TEST_CASE("CLI: an unknown subcommand is named with the nearest one, exit 2",
          "[io][cli][bad-input]") {
  const std::pair<const char*, const char*> cases[] = {
      {"evl", "eval"}, {"simualte", "simulate"}, {"golde", "golden"}, {"verfy", "verify"}};
  for (const auto& [given, nearest] : cases) {
    const CommandResult run = runCoop({given, paperScenarioPath()});
    INFO(given);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK(run.err == "coop: error: unknown subcommand '" + std::string(given) +
                         "'; did you mean '" + nearest + "'?\n");
  }
}
