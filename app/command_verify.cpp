// `coop verify [SCENARIO...] [--out DIR] [--quick] [--seed N] [--only NAME...] [--results DIR]
// [--json] [--junit FILE]`: runs every registered check (verification/lib) on the built-in
// systems or, with scenarios, on each scenario's system, and writes DIR/report.md and
// DIR/report.html. Exit 0 only when every check passes (not applicable counts as passing);
// otherwise the failed checks are named on stderr and the exit code is 1 (main.cpp turns the
// exception into it); a scenario that cannot be used exits 2 before anything runs.
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_values.hpp"
#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/progress.hpp"
#include "coop/sim/output.hpp"
#include "coop/verification/check.hpp"
#include "coop/verification/report.hpp"
#include "coop/verification/user_system.hpp"

namespace coop::cli {

namespace {

constexpr std::uint64_t kDefaultSeed = 20240615;

struct VerifyOptions {
  std::string out_directory = "verify-out";
  bool quick = false;
  std::string seed;  // empty: kDefaultSeed
  std::vector<std::string> only;
  std::string results_directory;
  std::vector<std::string> scenarios;
  bool json = false;
  std::string junit;
  std::string jobs;  // empty: one per core
  bool quiet = false;
};

/// The command-line numbers, read like file keys (cli_values.hpp).
struct VerifyNumbers {
  std::uint64_t seed = kDefaultSeed;
  int jobs = 0;  // 0: one per core
};

VerifyNumbers readVerifyNumbers(const VerifyOptions& options) {
  VerifyNumbers n;
  if (!options.seed.empty()) n.seed = optionSeed("--seed", options.seed);
  if (!options.jobs.empty())
    n.jobs = static_cast<int>(optionInteger("--jobs", options.jobs, 1, 64));
  return n;
}

void runVerifyCommand(const VerifyOptions& options, const VerifyNumbers& numbers,
                      const std::string& command_line) {
  namespace v = coop::verification;
  v::CheckContext context;
  context.quick = options.quick;
  context.seed = numbers.seed;
  const v::CheckRegistry registry = v::builtinChecks().filtered(options.only);
  if (registry.checks().empty())
    throw io::InputError("command line", "--only", "matches no check (coop verify --list)");

  std::vector<std::shared_ptr<const v::UserSystem>> systems;
  for (const std::string& path : options.scenarios)
    systems.push_back(std::make_shared<const v::UserSystem>(v::loadUserSystem(path)));

  v::VerificationRun run;
  run.metadata = v::collectRunMetadata(context, command_line);
  const auto start = std::chrono::steady_clock::now();
  v::CheckRunOptions run_options;
  run_options.jobs = numbers.jobs > 0 ? numbers.jobs : v::defaultCheckJobs();
  run_options.progress = io::progressMode(options.quiet);
  if (systems.empty()) run.results = v::runChecks(registry, context, run_options);
  for (const auto& system : systems) {
    context.system = system;
    v::SystemSummary summary{system->path, system->sha256, system->scenario.model.numArms(), ""};
    for (v::CheckResult& r : v::runChecks(registry, context, run_options)) {
      r.system = system->label;
      if (!r.not_applicable)
        summary.checks_run += (summary.checks_run.empty() ? "" : ", ") + r.name;
      run.results.push_back(std::move(r));
    }
    run.systems.push_back(summary);
  }
  run.metadata.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::string results = options.results_directory;
  if (results.empty()) {
    const char* env = std::getenv("COOP_RESULTS_DIR");
    if (env != nullptr) results = env;
  }
  run.external_printed_equations = v::loadPrintedEquationRecords(results);
  v::writeReports(run, options.out_directory);

  if (!options.junit.empty())
    sim::writeFileAtomically(options.junit, v::junitXml(command_line, run.results));
  std::ostream& out = options.json ? std::cerr : std::cout;
  for (const v::SystemSummary& s : run.systems)
    out << "system " << s.path << " (sha256 " << s.sha256 << ", N = " << s.arms << ")\n";
  for (const v::CheckResult& r : run.results) {
    std::string verdict = r.verdict();
    for (char& c : verdict) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    out << std::left << std::setw(15) << verdict << r.name
        << (r.system.empty() ? "" : " [" + r.system + "]");
    if (r.not_applicable)
      out << "  " << r.notes.front();
    else if (r.informational)
      out << "  " << r.worst_error << (r.unit.empty() ? "" : " " + r.unit) << " (" << r.samples
          << " samples)";
    else
      out << "  worst " << r.worst_error << (r.unit.empty() ? "" : " " + r.unit) << " (tolerance "
          << r.tolerance << ", " << r.samples << " samples)";
    out << "\n";
  }
  out << "report: " << options.out_directory << "/report.md, " << options.out_directory
      << "/report.html\n"
      << std::flush;
  if (options.json) std::cout << v::resultsJson(run.results, run.metadata) << std::flush;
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
  verify->add_option("scenario", options->scenarios,
                     "closed-loop scenario files: run every applicable check on each one's "
                     "system (default: the built-in systems)");
  verify->add_flag("--json", options->json, "results as JSON on stdout (the text goes to stderr)");
  verify->add_option("--junit", options->junit, "write the results as JUnit XML to FILE");
  verify->add_option("--out", options->out_directory, "report directory (default verify-out)");
  verify->add_flag("--quick", options->quick, "reduced sample sizes (under a minute)");
  verify->add_option("--seed", options->seed,
                     "base seed of the random states, a whole number 0 to 2^63-1 (default " +
                         std::to_string(kDefaultSeed) + ")");
  verify->add_option("--jobs", options->jobs,
                     "checks run at the same time, 1 to 64 (default: one per core); the results "
                     "and the report do not depend on it");
  verify->add_flag("--quiet", options->quiet, "no progress line on stderr");
  verify->add_option("--only", options->only, "run only the checks whose names contain these");
  verify->add_option("--results", options->results_directory,
                     "directory of printed-equation JSON records of other suites (default "
                     "$COOP_RESULTS_DIR)");
  verify->add_flag("--list", *list, "list the checks and exit");
  verify->callback([options, list, verify] {
    const VerifyNumbers numbers = readVerifyNumbers(*options);
    if (*list) {
      const coop::verification::CheckRegistry registry = coop::verification::builtinChecks();
      for (const auto& c : registry.checks()) std::cout << c.name << "  " << c.title << "\n";
      return;
    }
    std::string command_line = "coop verify";
    if (options->quick) command_line += " --quick";
    command_line += " --seed " + std::to_string(numbers.seed) + " --out " + options->out_directory;
    for (const auto& o : options->only) command_line += " --only " + o;
    for (const auto& s : options->scenarios) command_line += " " + s;
    (void)verify;
    runVerifyCommand(*options, numbers, command_line);
  });
}

}  // namespace coop::cli
