// `coop golden [--update] [--dir DIR] [--quick]`: the golden-trajectory regression of issue 5
// (verification/lib golden.hpp). Without --update: re-simulates every stored case on the
// reference plant, prints the largest difference of each file and column against its tolerance
// and fails (exit 1, main.cpp) when one is above it. With --update: regenerates the cases,
// prints what changed against the previous version (when there is one) and writes the CSVs and
// manifest.json (command, git revision, date, tolerance).
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/golden.hpp"

namespace coop::cli {

namespace {

struct GoldenOptions {
  std::string directory = coop::verification::defaultGoldenDirectory();
  bool update = false;
  bool quick = false;
};

/// Prints one line per file and column; returns the number of columns above tolerance.
int printDifferences(const std::vector<coop::verification::GoldenColumnDifference>& differences) {
  int above = 0;
  for (const auto& d : differences) {
    std::cout << "  " << std::left << std::setw(28) << d.file << std::setw(10) << d.column
              << " max |diff| " << std::setw(12) << d.max_difference << " at t = " << std::setw(6)
              << d.at_time << " s (tolerance " << d.tolerance << ")"
              << (d.passed() ? "" : "  ABOVE TOLERANCE") << "\n";
    if (!d.passed()) ++above;
  }
  return above;
}

void runGoldenCommand(const GoldenOptions& options) {
  namespace v = coop::verification;
  if (options.update && options.quick)
    throw io::InputError("command line", "--quick", "cannot be combined with --update");
  if (options.update) {
    const std::vector<v::GoldenCase> cases = v::generateGoldenCases();
    std::vector<v::GoldenTrajectory> trajectories;
    for (const v::GoldenCase& c : cases) {
      std::cerr << "simulating " << c.name << " on the reference plant\n";
      trajectories.push_back(v::simulateGoldenCase(c));
    }
    v::GoldenSet previous;
    bool have_previous = true;
    try {
      previous = v::readGoldenSet(options.directory);
    } catch (const io::InputError& e) {
      have_previous = false;
      std::cout << "no previous golden set (" << e.what() << ")\n";
    }
    for (const v::GoldenTrajectory& g : trajectories) {
      bool found = false;
      for (std::size_t i = 0; have_previous && i < previous.trajectories.size(); ++i) {
        if (previous.trajectories[i].name != g.name) continue;
        found = true;
        std::cout << g.name << ".csv against the previous version:\n";
        printDifferences(v::compareGoldenTrajectories(previous.trajectories[i], g));
      }
      if (!found) std::cout << g.name << ".csv: new\n";
    }
    const v::RunMetadata metadata =
        v::collectRunMetadata(v::CheckContext{}, "coop golden --update");
    const std::string command = options.directory == v::defaultGoldenDirectory()
                                    ? std::string("coop golden --update")
                                    : "coop golden --update --dir " + options.directory;
    v::writeGoldenSet(options.directory, cases, trajectories, command, metadata.git_revision,
                      metadata.date_utc);
    std::cout << "wrote " << cases.size() << " golden trajectories and manifest.json to "
              << options.directory << "\n";
    return;
  }
  const v::GoldenSet set = v::readGoldenSet(options.directory);
  std::cout << "golden set " << options.directory << " (revision "
            << set.manifest.value("revision", std::string("?")) << ", "
            << set.manifest.value("date", std::string("?")) << ")\n";
  int above = 0;
  for (std::size_t i = 0; i < set.cases.size(); ++i) {
    const bool paper = set.cases[i].definition.value("kind", std::string()) == "paper_closed_loop";
    const double until = options.quick && paper ? 4.0 : -1.0;
    const v::GoldenTrajectory fresh = v::simulateGoldenCase(set.cases[i], until);
    std::cout << set.cases[i].name << ".csv (" << fresh.rows.size() << " rows compared):\n";
    above += printDifferences(v::compareGoldenTrajectories(set.trajectories[i], fresh));
  }
  std::cout << std::flush;
  if (above > 0) {
    std::ostringstream message;
    message << above << " golden column(s) differ by more than their tolerance (coop golden "
            << "--update regenerates them when the change is intended)";
    throw std::runtime_error(message.str());
  }
  std::cout << "every golden trajectory matches within its tolerance\n";
}

}  // namespace

void registerGoldenCommand(CLI::App& app) {
  auto options = std::make_shared<GoldenOptions>();
  CLI::App* golden = app.add_subcommand(
      "golden",
      "Compare the reference plant against the golden trajectories (fixtures/golden; exit 1 on a "
      "difference above tolerance), or regenerate them with --update");
  golden->add_option("--dir", options->directory,
                     "golden directory (default: the source tree's "
                     "fixtures/golden)");
  golden->add_flag("--update", options->update,
                   "regenerate the trajectories and print what changed");
  golden->add_flag("--quick", options->quick, "compare only the first 4 s of the paper's case");
  golden->callback([options] { runGoldenCommand(*options); });
}

}  // namespace coop::cli
