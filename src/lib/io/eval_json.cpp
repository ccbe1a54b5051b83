#include "coop/io/eval_json.hpp"

#include "coop/io/json.hpp"

namespace coop::io {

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

nlohmann::json evalToJson(const Scenario& scenario, const EvalState& state) {
  nlohmann::json document;
  document["arms"] = scenario.model.numArms();
  document["reduced"] = reducedEvalToJson(scenario.model, state.object, state.input);
  return document;
}

}  // namespace coop::io
