// The JSON document of `coop eval`:
//   {"arms": N,
//    "reduced": {"H", "C", "C_paper", "D", "K": 6 x 6 lists of rows,
//                "h_xd", "h_r", "h_od", "h_g": 6, "acceleration": 6 ([a_COM; alpha], world),
//                "grasp_wrenches": N x 6 (h_i, world, about grasp point i), "storage": V}}
// "C" is the Christoffel-consistent C (CooperativeData::C), "C_paper" Eq. 15 as printed.
#pragma once

#include <nlohmann/json.hpp>

#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "coop/model/cooperative.hpp"

namespace coop::cli {

/// Evaluates the reduced model at one state (forwardDynamics of Eq. 13, the printed C of
/// Eq. 15, the storage V of Eq. 27) and returns the "reduced" member of the eval document.
nlohmann::json reducedEvalToJson(const CooperativeModel& model, const ObjectState& state,
                                 const CooperativeInput& input);

/// The whole eval document for a scenario and a state: {"arms": N, "reduced": {...}}.
/// Members computed by other implementations (the reference's) are added here beside
/// "reduced".
/// The Simbody reference at the same state: {"acceleration", "grasp_wrenches",
/// "constraint_error"}.
nlohmann::json referenceEvalToJson(const CooperativeModel& model, const ObjectState& state,
                                   const CooperativeInput& input);

nlohmann::json evalToJson(const io::Scenario& scenario, const io::EvalState& state);

}  // namespace coop::cli
