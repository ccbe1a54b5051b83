#include "eval_json.hpp"

#include <stdexcept>

#include "coop/io/input_error.hpp"
#include "coop/reference/reference_model.hpp"
#include "json.hpp"

namespace coop::cli {

nlohmann::json reducedEvalToJson(const CooperativeModel& model, const ObjectState& state,
                                 const CooperativeInput& input) {
  CooperativeData data(model);
  forwardDynamics(model, data, state, input);                         // Eq. 13-21 and Eq. 38
  computeCoriolisMatrixAsPrinted(model, data, state);                 // Eq. 15 as printed
  const double storage = computeStorageFunction(model, data, state);  // Eq. 27

  std::vector<Vec6> grasp_wrenches;
  for (const ArmData& arm : data.arms) grasp_wrenches.push_back(arm.grasp_wrench);

  nlohmann::json reduced;
  reduced["H"] = matrixToJson(data.H);
  reduced["C"] = matrixToJson(data.C);
  reduced["C_paper"] = matrixToJson(data.C_as_printed);
  reduced["D"] = matrixToJson(data.D);
  reduced["K"] = matrixToJson(data.K);
  reduced["h_xd"] = vectorToJson(data.h_xd);
  reduced["h_r"] = vectorToJson(data.h_r);
  reduced["h_od"] = vectorToJson(data.h_od);
  reduced["h_g"] = vectorToJson(data.h_g);
  reduced["acceleration"] = vectorToJson(data.acceleration);
  reduced["grasp_wrenches"] = vectorListToJson(grasp_wrenches);
  reduced["storage"] = storage;
  return reduced;
}

nlohmann::json referenceEvalToJson(const CooperativeModel& model, const ObjectState& state,
                                   const CooperativeInput& input) {
  const ReferenceEvaluation evaluation = evaluateReference(model, state, input);
  nlohmann::json reference;
  reference["acceleration"] = vectorToJson(evaluation.acceleration);
  reference["grasp_wrenches"] = vectorListToJson(evaluation.grasp_wrenches);
  reference["constraint_error"] = evaluation.constraint_error;
  return reference;
}

nlohmann::json evalToJson(const io::Scenario& scenario, const io::EvalState& state) {
  nlohmann::json document;
  document["arms"] = scenario.model.numArms();
  document["reduced"] = reducedEvalToJson(scenario.model, state.object, state.input);
  try {
    document["reference"] = referenceEvalToJson(scenario.model, state.object, state.input);
  } catch (const ReferenceSetupError& e) {
    // The reference refuses what Simbody cannot represent (e.g. an inertia that is not a rigid
    // body's) or start.
    throw io::InputError(scenario.path, e.key(), e.reason());
  } catch (const std::invalid_argument& e) {
    throw io::InputError(scenario.path, "", e.what());
  }
  return document;
}

}  // namespace coop::cli
