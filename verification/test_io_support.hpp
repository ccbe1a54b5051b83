// Shared helpers of the io test files (test_io_*.cpp): fixture paths, a scratch directory for
// generated (mostly bad) input files, and a checker for the InputError a loader throws.
#pragma once

#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <system_error>
#include <vector>

#include "coop/io/input_error.hpp"
#include "coop/io/process.hpp"

#ifndef COOP_FIXTURES_DIR
#error "COOP_FIXTURES_DIR must be defined by the build (verification/CMakeLists.txt)"
#endif

namespace coop::io::test {

inline std::string fixturePath(const std::string& relative) {
  return std::string(COOP_FIXTURES_DIR) + "/" + relative;
}

inline std::string paperScenarioPath() {
  return fixturePath("paper_peeling.yaml");
}
inline std::string paperMovingStatePath() {
  return fixturePath("states/paper_moving.yaml");
}
inline std::string paperStartStatePath() {
  return fixturePath("states/paper_start.yaml");
}

/// A fresh YAML tree of a fixture, to edit into a bad (or variant) input file.
inline YAML::Node loadFixtureYaml(const std::string& path) {
  return YAML::LoadFile(path);
}

/// A scratch directory, removed with everything in it when the object goes out of scope.
class ScratchDirectory {
 public:
  ScratchDirectory() {
    std::random_device seed;
    path_ = std::filesystem::temp_directory_path() /
            ("coop_io_test_" + std::to_string(seed()) + "_" + std::to_string(seed()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  std::string path() const { return path_.string(); }

  /// Writes `text` to a file `name` in this directory and returns its path.
  std::string writeText(const std::string& name, const std::string& text) const {
    const std::string file = (path_ / name).string();
    std::ofstream(file) << text;
    return file;
  }
  /// Writes a YAML tree to a file `name` in this directory and returns its path.
  std::string writeYaml(const std::string& name, const YAML::Node& root) const {
    YAML::Emitter out;
    out << root;
    return writeText(name, std::string(out.c_str()) + "\n");
  }

 private:
  std::filesystem::path path_;
};

/// Runs `load` and returns the InputError it throws; fails the test if it throws none.
template <class Load>
InputError requireInputError(Load&& load) {
  try {
    load();
  } catch (const InputError& error) {
    INFO("InputError: " << error.what());
    return error;
  }
  FAIL("expected an InputError, none was thrown");
  throw std::logic_error("unreachable");
}

/// Checks that `error` names `file` and `key` and that its reason contains `reason_part`.
inline void checkInputError(const InputError& error, const std::string& file,
                            const std::string& key, const std::string& reason_part) {
  INFO("what(): " << error.what());
  CHECK(error.file() == file);
  CHECK(error.key() == key);
  CHECK_THAT(error.reason(), Catch::Matchers::Contains(reason_part));
  CHECK(std::string(error.what()) ==
        (key.empty() ? file + ": " + error.reason() : file + ": " + key + ": " + error.reason()));
}

#ifdef COOP_BINARY
/// What the coop binary did: its exit code, stdout and stderr.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs the coop binary with `arguments` as its argument vector (no shell), with extra
/// environment entries `NAME=value`, in `working_directory` (empty: the test's), calling
/// `on_start` with its process id once started.
inline CommandResult runCoop(const std::vector<std::string>& arguments,
                             const std::vector<std::string>& environment = {},
                             const std::string& working_directory = "",
                             std::function<void(int pid)> on_start = {}) {
  std::vector<std::string> argv{COOP_BINARY};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  ProcessOptions options;
  options.environment = environment;
  options.working_directory = working_directory;
  options.on_start = std::move(on_start);
  options.stop_on_interrupt = false;
  const ProcessResult run = runProcess(argv, options);
  REQUIRE(run.term_signal == 0);
  return {run.exit_code, run.out, run.err};
}
#endif

}  // namespace coop::io::test
