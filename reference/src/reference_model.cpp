#include "coop/reference/reference_model.hpp"

#include "closed_chain_system.hpp"

namespace coop {

using reference_detail::ClosedChainSystem;

ReferenceSetupError::ReferenceSetupError(const std::string& key, const std::string& reason)
    : std::invalid_argument(key + ": " + reason), key_(key), reason_(reason) {}

struct ReferenceModel::Impl {
  Impl(const CooperativeModel& model, ReferenceGraspJoints grasp_joints)
      : plant(model, grasp_joints), state(plant.defaultState()) {}
  ClosedChainSystem plant;
  SimTK::State state;
};

const char* graspJointsName(ReferenceGraspJoints joints) {
  return joints == ReferenceGraspJoints::Mobilizers ? "mobilizers" : "constraints";
}

ReferenceModel::ReferenceModel(const CooperativeModel& model, ReferenceGraspJoints grasp_joints)
    : impl_(std::make_unique<Impl>(model, grasp_joints)) {}
ReferenceModel::~ReferenceModel() = default;
ReferenceModel::ReferenceModel(ReferenceModel&&) noexcept = default;
ReferenceModel& ReferenceModel::operator=(ReferenceModel&&) noexcept = default;

const CooperativeModel& ReferenceModel::model() const {
  return impl_->plant.model();
}

ReferenceEvaluation ReferenceModel::evaluate(const ObjectState& state,
                                             const CooperativeInput& input) {
  ReferenceEvaluation out;
  evaluate(state, input, out);
  return out;
}

void ReferenceModel::evaluate(const ObjectState& state, const CooperativeInput& input,
                              ReferenceEvaluation& out) {
  ClosedChainSystem& plant = impl_->plant;
  SimTK::State& s = impl_->state;
  reference_detail::checkInput(input, plant.model().numArms());
  plant.setFixedInput(&input);
  try {
    s.setTime(0.0);
    plant.placeBodies(s, state);
    // The bodies are placed on their welds exactly (Eq. 8-9), so this projection changes
    // nothing beyond rounding; it guards the evaluation against a mis-assembled state.
    plant.system().project(s, ClosedChainSystem::kPlacementTolerance);
    plant.system().realize(s, SimTK::Stage::Acceleration);
    plant.readEvaluation(s, out);
  } catch (...) {
    plant.setFixedInput(nullptr);
    throw;
  }
  plant.setFixedInput(nullptr);
}

ReferenceEvaluation evaluateReference(const CooperativeModel& model, const ObjectState& state,
                                      const CooperativeInput& input) {
  ReferenceModel reference(model);
  return reference.evaluate(state, input);
}

}  // namespace coop
