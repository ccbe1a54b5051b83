// libFuzzer target: one input is a scenario and a state file (split at the first line
// "#---state---"); both go through the io layer's parsing and validation exactly as the CLI's
// `coop eval` reads them, and an accepted pair through the reduced model's evaluation (Eq.
// 13-21, 15 as printed, 27). Bad input must end in coop::io::InputError; any other exception,
// a crash, a leak or undefined behaviour (the build adds ASan + UBSan) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "coop/io/eval_state.hpp"
#include "coop/io/input_error.hpp"
#include "coop/io/scenario.hpp"
#include "coop/io/yaml_read.hpp"
#include "coop/model/cooperative.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string separator = "#---state---";
  const std::size_t at = input.find(separator);
  const std::string scenario_text = input.substr(0, at);
  const std::string state_text =
      at == std::string::npos ? std::string() : input.substr(at + separator.size());
  try {
    const coop::io::Scenario scenario =
        coop::io::readScenario(coop::io::parseYamlText(scenario_text, "scenario.yaml"));
    if (at == std::string::npos) return 0;
    const coop::io::EvalState state =
        coop::io::readState(coop::io::parseYamlText(state_text, "state.yaml"), scenario.model);
    coop::CooperativeData model_data(scenario.model);
    coop::forwardDynamics(scenario.model, model_data, state.object, state.input);
    coop::computeCoriolisMatrixAsPrinted(scenario.model, model_data, state.object);
    (void)coop::computeStorageFunction(scenario.model, model_data, state.object);
  } catch (const coop::io::InputError&) {
    // refused with a message: the expected outcome for bad input
  }
  return 0;
}
