#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "eval_json.hpp"

namespace coop::cli {

namespace {

struct EvalOptions {
  std::string scenario_path;
  std::string state_path;
  int indent = -1;
};

void runEvalCommand(const EvalOptions& options) {
  const io::Scenario scenario = io::loadScenario(options.scenario_path);
  const io::EvalState state = io::loadState(options.state_path, scenario.model);
  // Everything is validated and computed before the first byte goes to stdout.
  const std::string text = evalToJson(scenario, state).dump(options.indent);
  std::cout << text << '\n' << std::flush;
}

}  // namespace

void registerEvalCommand(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand(
      "eval",
      "Evaluate the reduced model (Eq. 13-21, 27) at one state and print JSON: H, C, C_paper, "
      "D, K, h_xd, h_r, h_od, h_g, acceleration, grasp_wrenches, storage");
  eval->add_option("scenario", options->scenario_path, "scenario file (YAML)")->required();
  eval->add_option("--state", options->state_path, "state file (YAML)")->required();
  eval->add_option("--indent", options->indent,
                   "indent the JSON by this many spaces (default: one line)");
  eval->callback([options] { runEvalCommand(*options); });
}

}  // namespace coop::cli
