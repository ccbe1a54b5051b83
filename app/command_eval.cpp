#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "cli_values.hpp"
#include "commands.hpp"
#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "eval_json.hpp"

namespace coop::cli {

namespace {

constexpr long long kMaxIndent = 16;

/// The key path (`reduced.H[2][3]`) of the first NaN or infinity in `j`, or "".
std::string firstNonFinite(const nlohmann::json& j, const std::string& at) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : (at.empty() ? "." : at);
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string found = firstNonFinite(*it, at.empty() ? it.key() : at + "." + it.key());
      if (!found.empty()) return found;
    }
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string found = firstNonFinite(j[i], at + "[" + std::to_string(i) + "]");
      if (!found.empty()) return found;
    }
  }
  return "";
}

struct EvalOptions {
  std::string scenario_path;
  std::string state_path;
  std::string indent;  // empty: one line
};

void runEvalCommand(const EvalOptions& options) {
  const int indent =
      options.indent.empty()
          ? -1
          : static_cast<int>(optionInteger("--indent", options.indent, 0, kMaxIndent));
  const io::Scenario scenario = io::loadScenario(options.scenario_path);
  const io::EvalState state = io::loadState(options.state_path, scenario.model);
  // Everything is validated and computed before the first byte goes to stdout.
  const nlohmann::json document = evalToJson(scenario, state);
  const std::string non_finite = firstNonFinite(document, "");
  if (!non_finite.empty())
    throw std::runtime_error("the evaluation is not finite: " + non_finite +
                             " (extreme parameters or state); nothing printed");
  const std::string text = document.dump(indent);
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
                   "indent the JSON by this many spaces, 0-16 (default: one line)");
  eval->callback([options] { runEvalCommand(*options); });
}

}  // namespace coop::cli
