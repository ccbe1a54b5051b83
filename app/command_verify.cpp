// `coop verify [--out DIR] [--quick] [--seed N] [--only NAME...] [--results DIR]`: runs every
// registered check (verification/lib, issue 5) and writes DIR/report.md and DIR/report.html.
// Exit 0 only when every check passes; otherwise the failed checks are named on stderr and
// the exit code is 1 (main.cpp turns the exception into it).
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/report.hpp"

namespace coop::cli {

namespace {

struct VerifyOptions {
  std::string out_directory = "verify-out";
  bool quick = false;
  std::uint64_t seed = 20240615;
  std::vector<std::string> only;
  std::string results_directory;
};

void runVerifyCommand(const VerifyOptions& options, const std::string& command_line) {
  namespace v = coop::verification;
  v::CheckContext context;
  context.quick = options.quick;
  context.seed = options.seed;
  const v::CheckRegistry registry = v::builtinChecks().filtered(options.only);
  if (registry.checks().empty())
    throw io::InputError("command line", "--only", "matches no check (coop verify --list)");

  v::VerificationRun run;
  run.metadata = v::collectRunMetadata(context, command_line);
  const auto start = std::chrono::steady_clock::now();
  run.results = v::runChecks(registry, context);
  run.metadata.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string results = options.results_directory;
  if (results.empty()) {
    const char* env = std::getenv("COOP_RESULTS_DIR");
    if (env != nullptr) results = env;
  }
  run.external_printed_equations = v::loadPrintedEquationRecords(results);
  v::writeReports(run, options.out_directory);

  for (const v::CheckResult& r : run.results)
    std::cout << (r.passed ? "PASS  " : "FAIL  ") << r.name << "  worst " << r.worst_error
              << " (tolerance " << r.tolerance << ", " << r.samples << " samples)\n";
  std::cout << "report: " << options.out_directory << "/report.md, " << options.out_directory
            << "/report.html\n"
            << std::flush;
  const std::vector<std::string> failed = run.failedChecks();
  if (!failed.empty()) {
    std::ostringstream message;
    message << failed.size() << " of " << run.results.size() << " checks failed:";
    for (const std::string& name : failed) message << ' ' << name;
    throw std::runtime_error(message.str());
  }
}

}  // namespace

void registerVerifyCommand(CLI::App& app) {
  auto options = std::make_shared<VerifyOptions>();
  auto list = std::make_shared<bool>(false);
  CLI::App* verify = app.add_subcommand(
      "verify",
      "Run every cross-check (reduced model vs Newton-Euler and Simbody, Eq. 15, Appendix B, "
      "Eq. 6, grasp matrix, energy and passivity of Section 4.2, Theorem 1, the printed "
      "equations, the closed loop on both plants, the paper's claims with Fig. 7-14, the RMS "
      "errors with noise, the golden trajectories) and write report.md and report.html; exit 1 "
      "when a check fails");
  verify->add_option("--out", options->out_directory, "report directory (default verify-out)");
  verify->add_flag("--quick", options->quick, "reduced sample sizes (under a minute)");
  verify->add_option("--seed", options->seed, "base seed of the random states");
  verify->add_option("--only", options->only, "run only the checks whose names contain these");
  verify->add_option("--results", options->results_directory,
                     "directory of printed-equation JSON records of other suites (default "
                     "$COOP_RESULTS_DIR)");
  verify->add_flag("--list", *list, "list the checks and exit");
  verify->callback([options, list, verify] {
    if (*list) {
      const coop::verification::CheckRegistry registry = coop::verification::builtinChecks();
      for (const auto& c : registry.checks()) std::cout << c.name << "  " << c.title << "\n";
      return;
    }
    std::string command_line = "coop verify";
    if (options->quick) command_line += " --quick";
    command_line += " --seed " + std::to_string(options->seed) + " --out " + options->out_directory;
    for (const auto& o : options->only) command_line += " --only " + o;
    (void)verify;
    runVerifyCommand(*options, command_line);
  });
}

}  // namespace coop::cli
