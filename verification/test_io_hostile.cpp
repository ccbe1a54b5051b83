// Hostile input and interrupted runs through the coop binary (docs/security.md): no text of a
// path ever reaches a shell or gnuplot's parser, temporary files never follow a planted
// symlink, an interrupted `coop simulate` keeps a whole (incomplete) set and no temporary,
// command-line numbers and input files are refused like file keys (exit 2, one line).
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "coop/io/safe_write.hpp"
#include "coop/io/yaml_read.hpp"
#include "test_io_support.hpp"

using namespace coop::io;
using namespace coop::io::test;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int countLines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

/// Entries of `dir` whose names start with `prefix` or contain ".tmp".
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(".coop-staging-", 0) == 0 || name.find(".tmp") != std::string::npos)
      found.push_back(name);
  }
  return found;
}

bool haveGnuplot() {
  try {
    ProcessOptions o;
    o.stop_on_interrupt = false;
    return runProcess({"gnuplot", "--version"}, o).exit_code == 0;
  } catch (const std::exception&) {
    return false;
  }
}

/// The paper's scenario as a copy in `dir` under `name`.
std::string copyScenario(const fs::path& dir, const std::string& name) {
  const fs::path p = dir / name;
  fs::copy_file(paperScenarioPath(), p);
  return p.string();
}

/// The first staging directory in `out`, or an empty path.
fs::path stagingIn(const fs::path& out) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.path().filename().string().rfind(".coop-staging-", 0) == 0) return e.path();
  return {};
}

/// A thread joined when it goes out of scope, also when a REQUIRE throws before the join (a
/// joinable std::thread's destructor would end the whole test run).
struct JoinedThread {
  std::thread thread;
  ~JoinedThread() {
    if (thread.joinable()) thread.join();
  }
};

/// Sends `signal` to `pid` once `ready()` holds (polled every 20 ms, at most 60 s).
std::thread signalWhen(int pid, int signal, std::function<bool()> ready) {
  return std::thread([pid, signal, ready] {
    for (int i = 0; i < 3000 && !ready(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(pid, signal);
  });
}

}  // namespace

TEST_CASE("hostile: quotes, $(), backticks, spaces and newlines in paths run no command",
          "[io][cli][hostile]") {
  ScratchDirectory scratch;
  const std::string evil = "a 'b\" $(touch MARKER1) `touch MARKER2`\n;touch MARKER3;'";
  const fs::path dir = fs::path(scratch.path()) / ("in " + evil);
  fs::create_directories(dir);
  const std::string scenario = copyScenario(dir, "scenario " + evil + ".yaml");
  const fs::path out = fs::path(scratch.path()) / ("out " + evil);
  const CommandResult run =
      runCoop({"simulate", scenario, "--out", out.string(), "--duration", "0.3", "--noise", "off"},
              {}, scratch.path());
  INFO(run.err);
  CHECK(run.exit_code == 0);
  CHECK(fs::exists(out / "trajectory.csv"));
  CHECK(fs::exists(out / "summary.json"));
  if (haveGnuplot()) CHECK(fs::exists(out / "figure07.svg"));
  CHECK(leftovers(out).empty());
  // The summary names the scenario as given (user text stays data).
  CHECK(nlohmann::json::parse(slurp(out / "summary.json"))["scenario"] == scenario);
  for (const char* marker : {"MARKER1", "MARKER2", "MARKER3"}) {
    CHECK_FALSE(fs::exists(fs::path(scratch.path()) / marker));
    CHECK_FALSE(fs::exists(out / marker));
    CHECK_FALSE(fs::exists(fs::current_path() / marker));
  }
  // eval on the same hostile paths.
  const std::string state = (dir / ("state " + evil + ".yaml")).string();
  fs::copy_file(paperMovingStatePath(), state);
  const CommandResult eval = runCoop({"eval", scenario, "--state", state}, {}, scratch.path());
  CHECK(eval.exit_code == 0);
  CHECK_FALSE(fs::exists(fs::path(scratch.path()) / "MARKER1"));
}

TEST_CASE("hostile: a symlink planted at a temporary name is never followed",
          "[io][cli][hostile]") {
  ScratchDirectory scratch;
  const fs::path victim = fs::path(scratch.path()) / "victim.txt";
  std::ofstream(victim) << "precious\n";

  SECTION("createFileExclusively refuses an existing symlink") {
    const fs::path link = fs::path(scratch.path()) / "planted";
    fs::create_symlink(victim, link);
    CHECK_THROWS_WITH(createFileExclusively(link.string()),
                      Catch::Matchers::Contains("File exists"));
    fs::create_symlink(fs::path(scratch.path()) / "absent", fs::path(scratch.path()) / "dangling");
    CHECK_THROWS(createFileExclusively((fs::path(scratch.path()) / "dangling").string()));
    CHECK_FALSE(fs::exists(fs::path(scratch.path()) / "absent"));
    CHECK(slurp(victim) == "precious\n");
  }
  SECTION("writeFileAtomically replaces a symlink at the destination, not its target") {
    const fs::path link = fs::path(scratch.path()) / "out.txt";
    fs::create_symlink(victim, link);
    // Also at the fixed temporary names a writer might use (coop's former ones among them).
    for (const char* name : {"out.txt.tmp", ".out.txt.tmp", "out.txt~"})
      fs::create_symlink(victim, fs::path(scratch.path()) / name);
    writeFileAtomically(link.string(), "new\n");
    CHECK_FALSE(fs::is_symlink(link));
    CHECK(slurp(link) == "new\n");
    CHECK(slurp(victim) == "precious\n");
    CHECK(fs::is_symlink(fs::path(scratch.path()) / "out.txt.tmp"));  // not ours: left alone
    fs::remove(fs::path(scratch.path()) / "out.txt.tmp");
    fs::remove(fs::path(scratch.path()) / ".out.txt.tmp");
    CHECK(leftovers(scratch.path()).empty());
  }
  SECTION("coop simulate with symlinks at every formerly fixed temporary name") {
    const fs::path out = fs::path(scratch.path()) / "out";
    fs::create_directories(out);
    for (const char* name : {"trajectory.csv.tmp", "summary.json.tmp", "figure07.svg.tmp",
                             "figure14.svg.tmp", "gnuplot.log.tmp"})
      fs::create_symlink(victim, out / name);
    // And at the final names: the new files replace the links, never write through them.
    for (const char* name : {"trajectory.csv", "summary.json", "figure07.svg"})
      fs::create_symlink(victim, out / name);
    const CommandResult run = runCoop({"simulate", paperScenarioPath(), "--out", out.string(),
                                       "--duration", "0.3", "--noise", "off"});
    INFO(run.err);
    CHECK(run.exit_code == 0);
    CHECK(slurp(victim) == "precious\n");
    CHECK_FALSE(fs::is_symlink(out / "trajectory.csv"));
    CHECK_FALSE(fs::is_symlink(out / "summary.json"));
    CHECK(fs::is_symlink(out / "trajectory.csv.tmp"));  // not ours: left alone
    CHECK_FALSE(fs::exists(stagingIn(out)));
  }
}

TEST_CASE("hostile: an interrupted coop simulate keeps a whole set marked incomplete",
          "[io][cli][hostile][signal]") {
  ScratchDirectory scratch;
  const fs::path out = fs::path(scratch.path()) / "out";
  const bool gnuplot = haveGnuplot();
  // A previous, complete set (with figures when gnuplot is there) and a file of the user's.
  const CommandResult first = runCoop({"simulate", paperScenarioPath(), "--out", out.string(),
                                       "--duration", "0.3", "--noise", "off"});
  REQUIRE(first.exit_code == 0);
  std::ofstream(out / "notes.txt") << "mine\n";
  const std::string previous_summary = slurp(out / "summary.json");

  auto checkIncompleteSet = [&](const CommandResult& run, int signal, const std::string& why) {
    INFO(run.err);
    CHECK(run.exit_code == 128 + signal);
    CHECK(countLines(run.err) == 1);
    CHECK(run.out.empty());
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    CHECK(summary["complete"] == false);
    CHECK_THAT(summary["failure"].get<std::string>(), Catch::Matchers::Contains(why));
    for (const auto& f : summary["files"]) CHECK(fs::exists(out / f.get<std::string>()));
    CHECK_FALSE(fs::exists(out / "figure07.svg"));  // no figure of the previous set remains
    CHECK(slurp(out / "notes.txt") == "mine\n");
    CHECK(leftovers(out).empty());
  };

  SECTION("during the integration (SIGINT)") {
    JoinedThread killer;
    const auto start = std::chrono::steady_clock::now();
    const CommandResult run =
        runCoop({"simulate", paperScenarioPath(), "--out", out.string(), "--duration", "1000",
                 "--noise", "off"},
                {}, "", [&](int pid) {
                  killer.thread = signalWhen(pid, SIGINT, [&] {
                    const bool started = !stagingIn(out).empty();
                    if (started) std::this_thread::sleep_for(std::chrono::milliseconds(300));
                    return started;
                  });
                });
    killer.thread.join();
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
    checkIncompleteSet(run, SIGINT, "interrupted by SIGINT at t = ");
    CHECK_THAT(slurp(out / "trajectory.csv"), Catch::Matchers::Contains("# INCOMPLETE"));
    CHECK(nlohmann::json::parse(slurp(out / "summary.json"))["end_time_s"].get<double>() < 1000.0);
  }
  SECTION("while the figures are drawn (SIGTERM)") {
    // A gnuplot that announces itself in its working directory and then takes its time.
    const fs::path bin = fs::path(scratch.path()) / "bin";
    fs::create_directories(bin);
    std::ofstream(bin / "gnuplot") << "#!/bin/sh\ntouch drawing\nexec sleep 60\n";
    fs::permissions(bin / "gnuplot", fs::perms::owner_all);
    JoinedThread killer;
    const auto start = std::chrono::steady_clock::now();
    const CommandResult run =
        runCoop({"simulate", paperScenarioPath(), "--out", out.string(), "--duration", "0.3",
                 "--noise", "off"},
                {"PATH=" + bin.string() + ":/usr/bin:/bin"}, "", [&](int pid) {
                  killer.thread = signalWhen(pid, SIGTERM, [&] {
                    const fs::path staging = stagingIn(out);
                    return !staging.empty() && fs::exists(staging / "drawing");
                  });
                });
    killer.thread.join();
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(30));
    checkIncompleteSet(run, SIGTERM, "interrupted by SIGTERM while drawing the figures");
    CHECK(slurp(out / "summary.json") != previous_summary);
  }
  (void)gnuplot;
}

TEST_CASE("hostile: command-line numbers are read like file keys", "[io][cli][hostile]") {
  ScratchDirectory scratch;
  const std::string out = scratch.path() + "/out";
  auto refused = [&](const std::vector<std::string>& args, const std::string& option,
                     const std::string& reason) {
    const CommandResult run = runCoop(args);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(option + ": "));
    CHECK_THAT(run.err, Catch::Matchers::Contains(reason));
    CHECK_FALSE(fs::exists(out));
  };
  const std::string s = paperScenarioPath();
  refused({"simulate", s, "--out", out, "--duration", "nan"}, "--duration", "expected a number");
  refused({"simulate", s, "--out", out, "--duration", "inf"}, "--duration", "");
  refused({"simulate", s, "--out", out, "--duration", "-1"}, "--duration", "within");
  refused({"simulate", s, "--out", out, "--duration", "1e9"}, "--duration", "within");
  refused({"simulate", s, "--out", out, "--duration", "60000"}, "--duration", "control steps");
  refused({"simulate", s, "--out", out, "--duration", "40000"}, "--duration", "GB of output rows");
  // 1e6 rows of 3 arms: about 3.9 GB with the per-arm samples and columns (1 GB without them).
  refused({"simulate", s, "--out", out, "--duration", "10000"}, "--duration", "GB of output rows");
  refused({"simulate", s, "--out", out, "--seed", "18446744073709551616"}, "--seed", "whole");
  refused({"simulate", s, "--out", out, "--seed", "-1"}, "--seed", "within");
  refused({"simulate", s, "--out", out, "--seed", "1.5"}, "--seed", "whole");
  refused({"eval", s, "--state", paperMovingStatePath(), "--indent", "100000000"}, "--indent",
          "within");
  refused({"eval", s, "--state", paperMovingStatePath(), "--indent", "-2"}, "--indent", "within");
  // Every subcommand's numbers (the checks come before any file is read or written).
  refused({"verify", "--list", "--seed", "-1"}, "--seed", "within");
  refused({"verify", "--list", "--seed", "18446744073709551616"}, "--seed", "whole");
  refused({"verify", "--list", "--seed", "1e3"}, "--seed", "whole");
  refused({"verify", "--out", out, "--jobs", "0"}, "--jobs", "within [1, 64]");
  refused({"verify", "--out", out, "--jobs", "nan"}, "--jobs", "whole");
  refused({"golden", "record", s, "--dir", out, "--duration", "nan"}, "--duration", "a number");
  refused({"golden", "record", s, "--dir", out, "--duration", "1e6"}, "--duration", "within");
  refused({"golden", "record", s, "--dir", out, "--rate", "inf"}, "--rate", "a number");
  refused({"golden", "record", s, "--dir", out, "--rate", "0"}, "--rate", "within");
  refused({"golden", "record", s, "--dir", out, "--tolerance", "position=0x10"},
          "--tolerance position", "a number");
  refused({"golden", "record", s, "--dir", out, "--tolerance", "wrench=-1"}, "--tolerance wrench",
          "within");
  refused({"sweep", "run", out, "--jobs", "0"}, "--jobs", "within [1, 1024]");
  refused({"sweep", "run", out, "--jobs", "1.5"}, "--jobs", "whole");
  refused({"sweep", "run", out, "--jobs", "99999999999999999999"}, "--jobs", "whole");
  refused({"sweep", "run", out, "--shard", "1/1"}, "--shard", "below N");
  refused({"sweep", "slurm", out, "--array-size", "-1"}, "--array-size", "within");
  refused({"sweep", "slurm", out, "--array-size", "1e2"}, "--array-size", "whole");
  for (const std::string time : {"1:60", "1-24", "1:2:3:4", "x", "1-2:60", ":5", "9999999999"})
    refused({"sweep", "slurm", out, "--time", time}, "--time", "expected a time limit");
  refused({"simulate", s, "--out", out, "--no-such-option"}, "coop: error", "not expected");
  const CommandResult indented =
      runCoop({"eval", s, "--state", paperMovingStatePath(), "--indent", "2"});
  CHECK(indented.exit_code == 0);
  CHECK(indented.out.rfind("{\n  \"", 0) == 0);
}

TEST_CASE("hostile: what the reference plant refuses is bad input (exit 2, one line)",
          "[io][cli][hostile]") {
  ScratchDirectory scratch;
  std::string text = slurp(paperScenarioPath());
  const std::string from = "  inertia: 8.0 ";
  REQUIRE(text.find(from) != std::string::npos);
  // Positive definite, so the scenario is valid for the reduced plant, but no rigid body has
  // these principal moments (5 > 1 + 1): Simbody cannot build it.
  const std::string s = scratch.writeText(
      "flat.yaml", text.replace(text.find(from), from.size(), "  inertia: [1, 1, 5]"));
  const std::string out = scratch.path() + "/out";
  auto refused = [&](const std::vector<std::string>& args) {
    const CommandResult run = runCoop(args);
    INFO(run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err,
               Catch::Matchers::Contains(s + ": object.inertia: not the inertia of a rigid body"));
    CHECK_FALSE(fs::exists(out));
  };
  refused({"simulate", s, "--plant", "reference", "--out", out, "--duration", "0.01"});
  refused({"golden", "record", s, "--dir", out, "--duration", "0.01"});
  const CommandResult reduced =
      runCoop({"simulate", s, "--out", out, "--duration", "0.01", "--quiet"});
  CHECK(reduced.exit_code == 0);
}

TEST_CASE("hostile: a bad simulation.reference.grasp_joints is bad input (exit 2, one line)",
          "[io][cli][hostile]") {
  ScratchDirectory scratch;
  std::string text = slurp(paperScenarioPath());
  const std::string from = "grasp_joints: mobilizers}";
  REQUIRE(text.find(from) != std::string::npos);
  const std::string s = scratch.writeText(
      "joints.yaml", text.replace(text.find(from), from.size(), "grasp_joints: tree}"));
  const std::string out = scratch.path() + "/out";
  // Read with the scenario, so refused for either plant and by every command that reads it.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", s, "--plant", "reference", "--out", out},
        std::vector<std::string>{"simulate", s, "--out", out},
        std::vector<std::string>{"golden", "record", s, "--dir", out, "--duration", "0.01"}}) {
    const CommandResult run = runCoop(args);
    INFO(args[0] << " " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains(
                            s + ": simulation.reference.grasp_joints: unknown choice 'tree' "
                                "(expected one of 'constraints', 'mobilizers')"));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("hostile: input files are regular, bounded and hold one YAML document", "[io][hostile]") {
  ScratchDirectory scratch;
  SECTION("a device") {
    const InputError e = requireInputError([] { loadYamlFile("/dev/zero"); });
    checkInputError(e, "/dev/zero", "", "not a regular file");
  }
  SECTION("a FIFO (no writer: must not block)") {
    const std::string fifo = scratch.path() + "/fifo.yaml";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const InputError e = requireInputError([&] { loadYamlFile(fifo); });
    checkInputError(e, fifo, "", "not a regular file");
  }
  SECTION("a file above 16 MiB") {
    const std::string big = scratch.path() + "/big.yaml";
    {
      std::ofstream f(big);
      const std::string line(1023, '#');
      for (int i = 0; i < 16 * 1024 + 1; ++i) f << line << '\n';
    }
    const InputError e = requireInputError([&] { loadYamlFile(big); });
    checkInputError(e, big, "", "above the limit of 16777216");
  }
  SECTION("a second YAML document") {
    const std::string two =
        scratch.writeText("two.yaml", slurp(paperScenarioPath()) + "---\na: 1\n");
    const InputError e = requireInputError([&] { loadYamlFile(two); });
    checkInputError(e, two, "", "more than one YAML document");
  }
  SECTION("a ',' where a document starts (a fuzzing find: yaml-cpp 0.7 looped without end)") {
    const auto start = std::chrono::steady_clock::now();
    const std::vector<std::pair<std::string, std::string>> starts = {
        {",", "line 1"},
        {", a: 1\n", "line 1"},
        {"# c\n\n  ,x\n", "line 3"},
        {"%YAML 1.2\n--- ,\n", "line 2"},
        {"&a !t ,\n", "line 1"},
        {"\xEF\xBB\xBF,", "line 1"}};
    for (const auto& [text, line] : starts)
      checkInputError(requireInputError([&] { parseYamlText(text, "c.yaml"); }), "c.yaml", line,
                      "a document cannot start with ','");
    // Text after the first document (here where the next one would start) is a second one.
    for (const std::string text : {"[1]\n,\n", "a: 1\n---\n,\n", "a: 1\n...\n, b\n"})
      checkInputError(requireInputError([&] { parseYamlText(text, "c.yaml"); }), "c.yaml", "",
                      "more than one YAML document");
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
    CHECK(parseYamlText("a: [1\n, 2]\nb: ',x'\n", "ok.yaml").isMap());  // a ',' inside is fine
    // The fuzzer's input: a scenario with pieces pasted into it, line 4 starting with ','.
    const std::string found =
        std::string(COOP_FIXTURES_DIR) + "/../fuzz/regressions/yaml_cpp_comma_hang.yaml";
    checkInputError(requireInputError([&] { loadYamlFile(found); }), found, "line 4",
                    "a document cannot start with ','");
  }
  SECTION("bytes YAML does not allow (a fuzzing find: yaml-cpp 0.7 looped on it)") {
    // The fuzzer's input, shortened: a comma and a run of 0xFF bytes.
    const std::string text = "," + std::string(80, '\xff') + "s\n";
    const auto start = std::chrono::steady_clock::now();
    const InputError e = requireInputError([&] { parseYamlText(text, "fuzz.yaml"); });
    checkInputError(e, "fuzz.yaml", "line 1", "not YAML text: byte 255");
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(1));
    checkInputError(requireInputError([] { parseYamlText("a: \x01\n", "c.yaml"); }), "c.yaml",
                    "line 1", "control character");
    checkInputError(requireInputError([] { parseYamlText("a: b\n\xc3(\n", "u.yaml"); }), "u.yaml",
                    "line 2", "malformed UTF-8");
    CHECK(parseYamlText("a: \xc2\xa7 \xe2\x80\x94\n", "ok.yaml").isMap());  // UTF-8 is fine
  }
  SECTION("through the binary: one line, exit 2") {
    const CommandResult run = runCoop({"eval", "/dev/zero", "--state", paperMovingStatePath()});
    CHECK(run.exit_code == 2);
    CHECK(countLines(run.err) == 1);
    CHECK(run.out.empty());
  }
}

TEST_CASE("hostile: no hang and no silent non-finite result", "[io][cli][hostile]") {
  ScratchDirectory scratch;
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string text = slurp(paperScenarioPath());
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    return scratch.writeText(name, text.replace(at, from.size(), to));
  };
  SECTION("a very stiff impedance axis: warned before, stopped within seconds, exit 1") {
    const std::string s = variant("stiff.yaml", "stiffness: [0, 16,", "stiffness: [0, 1.0e12,");
    const std::string out = scratch.path() + "/out";
    const auto start = std::chrono::steady_clock::now();
    const CommandResult run = runCoop({"simulate", s, "--out", out, "--duration", "5"});
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains("discretely unstable"));
    CHECK_THAT(run.err, Catch::Matchers::Contains("derivative evaluations in one control period"));
    CHECK(countLines(run.err) == 2);  // the warning and the reason
    CHECK(nlohmann::json::parse(slurp(fs::path(out) / "summary.json"))["complete"] == false);
  }
  SECTION("an object inertia of 1e-300 on the reference plant: stopped within seconds, exit 1") {
    // (Simbody's steps shrink towards 1e-307 s: without the step budget of ReferenceSimulator
    // these 0.01 s did not finish within 60 s.) With every arm welded by a constraint: with
    // grasp_joints: mobilizers (the fixture's) arms 2 and 3 are rigid parts of the object's
    // body, which is then well conditioned and runs (0.5 s: 1e-9 from the reduced plant).
    std::string text = slurp(paperScenarioPath());
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"inertia: 8.0 ", "inertia: 1.0e-300 "},
          {"grasp_joints: mobilizers}", "grasp_joints: constraints}"}}) {
      const auto at = text.find(from);
      REQUIRE(at != std::string::npos);
      text.replace(at, from.size(), to);
    }
    const std::string s = scratch.writeText("tiny_inertia.yaml", text);
    const std::string out = scratch.path() + "/out_reference";
    const auto start = std::chrono::steady_clock::now();
    const CommandResult run = runCoop(
        {"simulate", s, "--plant", "reference", "--out", out, "--duration", "0.01", "--quiet"});
    CHECK(std::chrono::steady_clock::now() - start < std::chrono::seconds(20));
    CHECK(run.exit_code == 1);
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains("too stiff or ill-conditioned"));
    CHECK(nlohmann::json::parse(slurp(fs::path(out) / "summary.json"))["complete"] == false);
  }
  SECTION("coop eval refuses a non-finite result") {
    std::string state = slurp(paperMovingStatePath());
    const std::string from = "velocity: [0.1, -0.05, 0.02]";
    state.replace(state.find(from), from.size(), "velocity: [1e200, 1e200, 1e200]");
    const CommandResult run =
        runCoop({"eval", paperScenarioPath(), "--state", scratch.writeText("s.yaml", state)});
    CHECK(run.exit_code == 1);
    CHECK(run.out.empty());
    CHECK(countLines(run.err) == 1);
    CHECK_THAT(run.err, Catch::Matchers::Contains("not finite: reduced."));
  }
}
