// `coop simulate SCENARIO [--plant reduced|reference] [--out DIR] [--seed N] [--noise on|off]
//  [--duration T] [--strict]`: the closed loop of Fig. 4 on one plant, writing trajectory.csv,
// summary.json and the paper's Fig. 7-14 as SVG to DIR.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/interrupt.hpp"
#include "coop/io/progress.hpp"
#include "coop/io/safe_write.hpp"
#include "coop/sim/output.hpp"
#include "coop/sim/run_limits.hpp"
#include "coop/sim/scenario_sections.hpp"

namespace coop::cli {

namespace {

struct SimulateOptions {
  std::string scenario_path;
  std::string plant = "reduced";
  std::string out = "simulation";
  std::string seed;      // empty: the scenario's noise.seed
  std::string noise;     // empty: the scenario's noise.enabled
  std::string duration;  // empty: the scenario's simulation.duration
  bool strict = false;   // exit 1 when an acceptance check fails
  bool quiet = false;    // no progress on stderr
};

void runSimulateCommand(const SimulateOptions& o) {
  // Command-line numbers first, read like file keys (cli_values.hpp).
  const double duration =
      o.duration.empty() ? -1.0 : optionNumber("--duration", o.duration, 1e-9, sim::kMaxDuration);
  const std::optional<std::uint64_t> seed =
      o.seed.empty() ? std::nullopt : std::optional(optionSeed("--seed", o.seed));
  sim::ClosedLoopScenario scenario = sim::loadClosedLoopScenario(o.scenario_path);
  for (const std::string& w : sim::sanityWarnings(scenario))
    std::cerr << "coop simulate: warning: " << o.scenario_path << ": " << w << '\n';
  const sim::PlantKind kind =
      o.plant == "reference" ? sim::PlantKind::Reference : sim::PlantKind::Reduced;
  sim::RunOptions run;
  run.duration = duration > 0.0 ? duration : scenario.simulation.duration;
  run.noise = o.noise.empty() ? scenario.noise.enabled : o.noise == "on";
  run.seed = seed.value_or(scenario.noise.seed);
  sim::checkRunSize(scenario, run, o.scenario_path,
                    duration > 0.0 ? "--duration" : o.scenario_path);
  for (const std::string& w : sim::impedanceStabilityWarnings(scenario, o.scenario_path))
    std::cerr << "coop simulate: warning: " << w << '\n';
  // What the plant refuses (e.g. Simbody) is bad input, found before --out is touched.
  auto plant = sim::makeScenarioPlant(kind, scenario, o.scenario_path);

  namespace fs = std::filesystem;
  // The files of a set; the previous set in --out is replaced as a whole (coop/io/safe_write.hpp).
  const std::string csv = "trajectory.csv", summary_file = "summary.json";
  std::vector<std::string> owned{csv, summary_file};
  for (const std::string& f : sim::allFigureFiles()) owned.push_back(f);
  const io::InterruptGuard interrupts;  // SIGINT/SIGTERM: stop, keep what is complete
  std::unique_ptr<io::OutputSet> output;
  try {
    output = std::make_unique<io::OutputSet>(o.out, owned);
  } catch (const std::runtime_error& e) {
    throw io::InputError("--out", "", e.what());
  }

  // Progress on stderr (coop/io/progress.hpp): the simulated time, the percentage and an ETA.
  io::ProgressReporter progress(std::string("coop simulate ") + sim::plantName(kind), run.duration,
                                "s simulated", io::progressMode(o.quiet));
  run.progress = [&progress](double t, double) { progress.update(t); };
  const sim::RunResult result = sim::runClosedLoop(scenario, *plant, run);
  if (result.complete) progress.finish();

  const sim::RunDescription description{o.scenario_path};
  sim::writeTrajectoryCsv(output->stagedPath(csv), scenario, result, description);
  std::vector<std::string> files{csv};
  std::string figure_error;
  if (io::interruptSignal() == 0) {
    try {
      for (const std::string& f : sim::writeFigures(output->staging(), csv, scenario, result))
        files.push_back(f);
    } catch (const std::exception& e) {
      figure_error = e.what();
      files.resize(1);
      if (io::interruptSignal() == 0)
        std::cerr << "coop simulate: warning: no figures: " << figure_error << '\n';
    }
  }
  files.push_back(summary_file);
  sim::RunResult described = result;
  if (const int signal = io::interruptSignal(); signal != 0 && described.complete) {
    described.complete = false;  // interrupted while drawing: the set lacks its figures
    described.failure = "interrupted by " + io::signalName(signal) + " while drawing the figures";
  }
  const auto summary = sim::summaryJson(scenario, described, description, files, figure_error);
  sim::writeFileAtomically(output->stagedPath(summary_file), summary.dump(2) + "\n");
  output->commit(files, summary_file);
  if (const int signal = io::interruptSignal(); signal != 0)
    throw io::Interrupted(signal, "simulation interrupted by " + io::signalName(signal) + " (" +
                                      described.failure + "; what was computed is in " + o.out +
                                      ", marked incomplete)");

  if (!result.complete)
    throw std::runtime_error("simulation stopped at t = " + std::to_string(result.end_time) +
                             " s: " + result.failure + " (what was computed is in " + o.out +
                             ", marked incomplete)");
  const auto& acceptance = summary["acceptance"];
  std::cout << "coop simulate: " << sim::plantName(kind) << " plant, " << result.end_time
            << " s simulated in " << result.wall_seconds << " s; noise "
            << (result.noise ? "on" : "off") << ", seed " << result.seed << "; acceptance "
            << (result.noise ? "not applicable (noise on)"
                             : (acceptance["passed"].get<bool>() ? "passed" : "FAILED"))
            << "; files in " << o.out << '\n';
  if (o.strict && !acceptance["passed"].get<bool>()) {
    std::string failed;
    for (const auto& c : acceptance["checks"])
      if (!c["pass"].get<bool>())
        failed += (failed.empty() ? "" : ", ") + c["name"].get<std::string>();
    throw std::runtime_error("acceptance failed (--strict): " + failed);
  }
}

}  // namespace

void registerSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run the closed loop (controller Eq. 4, 22-26, peeling environment, noise) on one plant "
      "and write trajectory.csv, summary.json and the paper's Figures 7-14 (SVG)");
  cmd->add_option("scenario", options->scenario_path, "scenario file (YAML)")->required();
  cmd->add_option("--plant", options->plant, "plant: reduced (Eq. 13) or reference (Simbody)")
      ->check(CLI::IsMember({"reduced", "reference"}));
  cmd->add_option("--out", options->out, "output directory (created)");
  cmd->add_option("--seed", options->seed,
                  "noise seed, a whole number 0 to 2^63-1 (default: the scenario's noise.seed)");
  cmd->add_option("--noise", options->noise, "on or off (default: the scenario's noise.enabled)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--duration", options->duration,
                  "simulated time [s] (default: the scenario's simulation.duration)");
  cmd->add_flag("--quiet", options->quiet, "no progress line on stderr");
  cmd->add_flag("--strict", options->strict,
                "exit 1 when an acceptance check fails (judged with noise on as well)");
  cmd->callback([options] { runSimulateCommand(*options); });
}

}  // namespace coop::cli
