// Internal: the Simbody closed-chain system shared by ReferenceModel and ReferenceSimulator.
// Not installed; the only file besides the .cpp files that includes Simbody.
#pragma once

#include <Simbody.h>

#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/reference/reference_model.hpp"

namespace coop::reference_detail {

// ---------------------------------------------------------------------------------------
// Conversions at the Simbody boundary. Simbody's SpatialVec is [angular; linear]; coop's
// twists and wrenches are [linear; angular].

inline SimTK::Vec3 toSimTK(const Vec3& v) {
  return SimTK::Vec3(v.x(), v.y(), v.z());
}
inline Vec3 toEigen(const SimTK::Vec3& v) {
  return Vec3(v[0], v[1], v[2]);
}
inline Mat3 toEigen(const SimTK::Mat33& m) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}
inline SimTK::Mat33 toSimTK(const Mat3& m) {
  SimTK::Mat33 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return r;
}
/// [linear; angular] -> SpatialVec(angular, linear)
inline SimTK::SpatialVec toSpatialVec(const Vec6& v) {
  return SimTK::SpatialVec(toSimTK(Vec3(v.tail<3>())), toSimTK(Vec3(v.head<3>())));
}
/// SpatialVec(angular, linear) -> [linear; angular]
inline Vec6 fromSpatialVec(const SimTK::SpatialVec& v) {
  Vec6 r;
  r << toEigen(v[1]), toEigen(v[0]);
  return r;
}

/// Where the Force::Custom gets its inputs from: a fixed input (one-shot evaluation) or an
/// input function of (t, object state) (time integration).
struct InputSource {
  const CooperativeInput* fixed = nullptr;
  InputFunction function;
  mutable CooperativeInput scratch;  ///< filled by `function`, sized for N
};

/// The Simbody system of reference_model.hpp. Not copyable or movable (the force element
/// holds a pointer to it).
class ClosedChainSystem {
 public:
  ClosedChainSystem(const CooperativeModel& model, ReferenceGraspJoints grasp_joints);
  ClosedChainSystem(const ClosedChainSystem&) = delete;
  ClosedChainSystem& operator=(const ClosedChainSystem&) = delete;

  const CooperativeModel& model() const { return model_; }
  ReferenceGraspJoints graspJoints() const { return grasp_joints_; }
  const SimTK::MultibodySystem& system() const { return system_; }
  SimTK::MultibodySystem& updSystem() { return system_; }
  const SimTK::SimbodyMatterSubsystem& matter() const { return matter_; }
  /// The state made by realizeTopology/realizeModel, to copy from.
  const SimTK::State& defaultState() const { return default_state_; }

  void setFixedInput(const CooperativeInput* input) { inputs_.fixed = input; }
  void setInputFunction(InputFunction function) { inputs_.function = std::move(function); }
  bool hasInputs() const { return inputs_.fixed != nullptr || bool(inputs_.function); }

  /// Sets q and u: the object at `object` (quaternion as given, normalized), each Free EE body
  /// on its weld by Eq. 8-9 (p_i = p_o + R_WO ^O p_oi, q_i = q_o (x) ^O q_i, v_i = v_o + w x
  /// r_i, w_i = w_o); a Weld-mobilized EE body has no q or u of its own. Validates the state.
  void placeBodies(SimTK::State& s, const ObjectState& object) const;
  /// The object's pose (Free q: quaternion [w, x, y, z], normalized, then position) and COM
  /// twist (Free u: [w; v] in ground) from the state variables.
  ObjectState objectState(const SimTK::State& s) const;
  /// The inputs at the state's time and object state (validated for N arms).
  const CooperativeInput& inputsAt(const SimTK::State& s) const;

  /// F_i of Eq. 7 from EE body i's pose and twist in `s` (realized to Velocity), world, about
  /// the EE origin.
  Vec6 impedanceWrench(int arm, const SimTK::State& s, const CooperativeInput& input) const;
  /// Gravity + (-h_e at the tool point) + h~_o, as a wrench about the COM (world), at `s`
  /// (realized to Position).
  Vec6 objectLoadWrench(const SimTK::State& s, const CooperativeInput& input) const;

  /// Reads the results from `s` (realized to Acceleration).
  void readEvaluation(const SimTK::State& s, ReferenceEvaluation& out) const;
  /// Over the Constraint::Weld welds only (a Weld mobilizer has no error).
  ReferenceConstraintErrors constraintErrors(const SimTK::State& s) const;
  /// Sum over the Constraint::Weld welds only (a Weld mobilizer does no work by construction).
  double weldPower(const SimTK::State& s) const;
  /// Kinetic + gravity + spring potentials (see ReferenceSimulator::getTotalEnergy).
  double totalEnergy(const SimTK::State& s) const;

  /// Position projection tolerance of a one-shot evaluation after exact placement.
  static constexpr double kPlacementTolerance = 1e-12;

 private:
  CooperativeModel model_;
  ReferenceGraspJoints grasp_joints_;
  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_;
  SimTK::GeneralForceSubsystem forces_;
  SimTK::MobilizedBody::Free object_;
  /// EE body i (a Free body or a Weld child of the object), one per arm.
  std::vector<SimTK::MobilizedBody> end_effectors_;
  /// The EE bodies on Free mobilizers and their Constraint::Weld welds, arm welded_arms_[k].
  std::vector<SimTK::MobilizedBody::Free> free_end_effectors_;
  std::vector<SimTK::Constraint::Weld> welds_;
  std::vector<int> welded_arms_;
  /// weld_of_arm_[i]: index into welds_ of arm i's Constraint::Weld, -1 for a Weld mobilizer.
  std::vector<int> weld_of_arm_;
  std::vector<SimTK::Transform> X_O_Xi_;  ///< grasp poses ^O x_i
  InputSource inputs_;
  SimTK::State default_state_;

  friend class PlantLoads;
};

/// Validates an input for N arms (sizes, finiteness). Throws std::invalid_argument.
void checkInput(const CooperativeInput& input, int num_arms);
/// Validates an object state (finite, non-zero quaternion). Throws std::invalid_argument.
void checkObjectState(const ObjectState& state);

}  // namespace coop::reference_detail
