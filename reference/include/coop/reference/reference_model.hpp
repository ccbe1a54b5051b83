// The closed-chain reference of the plant of design §3, built on Simbody: the ground truth the
// reduced model (model/, Eq. 13-21) is verified against.
//
// The Simbody system, for any N >= 1:
//  - the object: a Free body whose body frame is its COM frame {O} (mass m_o, inertia J_o about
//    the COM in {O}), under gravity;
//  - one virtual end-effector (EE) body per arm, body frame = the EE frame {X_i} (mass m_i at
//    its origin, rotational inertia J_i in {X_i}), NOT under gravity, each on its own Free
//    mobilizer;
//  - one Constraint::Weld per arm between the EE body (identity frame) and the object at the
//    grasp pose ^O x_i (Eq. 8), so the system is a set of closed chains through ground
//    (ReferenceGraspJoints::Constraints, the default); or, with
//    ReferenceGraspJoints::Mobilizers, that weld for arm 1 only and the EE bodies of arms
//    2..N on Weld mobilizers, children of the object at ^O x_i (one closed chain left).
// Forces (one Force::Custom):
//  - on EE body i, the arm impedance law (Eq. 7, design §3), evaluated from the EE body's own
//    pose and twist as Simbody integrates them:
//      F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + [k_i (p_i^d - p_i); -kappa_i e(q_i, q_i^d)]
//            + h_i^d + h~_i,   M_i xdd_i^d = [m_i a_i^d; J_i^W alpha_i^d],
//    with the desired EE motion from the desired object motion by the rigid grasp (Eq. 8-10);
//  - on the object: gravity m_o g at the COM, -h_e at the tool point, the disturbance h~_o.
// Simbody's own dynamics supplies M_i xdd_i + w x J_i w on the EE bodies and the weld reactions
// h_i, read back from the constraint forces.
//
// Public types are coop types; no Simbody header is included here (pimpl).
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/model/cooperative.hpp"

namespace coop {

/// What the Simbody reference cannot represent or start, found before the first step: a model
/// (a non-physical inertia), an integrator setting, or an initial state Simbody's projection or
/// integrator refuses. `key()` names the scenario key (e.g. "object.inertia",
/// "simulation.reference"), `reason()` says why on one line; callers that read a scenario
/// report it as bad input (coop::sim::makeScenarioPlant).
class ReferenceSetupError : public std::invalid_argument {
 public:
  /// what() is "key: reason".
  ReferenceSetupError(const std::string& key, const std::string& reason);
  /// The scenario key, e.g. "object.inertia".
  const std::string& key() const { return key_; }
  /// Why, on one line.
  const std::string& reason() const { return reason_; }

 private:
  std::string key_, reason_;
};

/// How the EE bodies are joined to the object (scenario key simulation.reference.grasp_joints).
///  - Constraints: every EE body on its own Free mobilizer, welded to the object by a
///    Constraint::Weld: N closed chains. Every grasp wrench is a constraint force, and the weld
///    errors and the weld power are checked for every arm.
///  - Mobilizers: arm 1 as above (the plant stays a closed chain); the EE bodies of arms 2..N
///    are MobilizedBody::Weld children of the object at ^O x_i, so their grasp wrenches are
///    mobilizer reactions and they have no weld error or weld power. Same dynamics; the
///    constrained forward dynamics costs about the square of the number of welds less
///    (docs/reference-performance.md).
enum class ReferenceGraspJoints { Constraints, Mobilizers };

/// "constraints" / "mobilizers".
const char* graspJointsName(ReferenceGraspJoints joints);

/// Largest constraint violations over all welds (each a max-abs over the weld's 6 equations:
/// 3 orientation rows, dimensionless ~ rad, then 3 position rows in m, or their derivatives).
struct ReferenceConstraintErrors {
  double position = 0.0;      ///< [m] / [rad]
  double velocity = 0.0;      ///< [m/s] / [rad/s]
  double acceleration = 0.0;  ///< [m/s^2] / [rad/s^2]
};

/// The reference's forward dynamics at one state.
struct ReferenceEvaluation {
  Vec6 acceleration = Vec6::Zero();  ///< object [a_COM; alpha] (world)
  /// h_i: wrench EE i exerts on the object through weld i, about the grasp point (world), from
  /// Simbody's constraint forces (a Constraint::Weld) or its mobilizer reaction (a Weld
  /// mobilizer, ReferenceGraspJoints::Mobilizers).
  std::vector<Vec6> grasp_wrenches;
  /// Weld i's wrench on EE body i, about the EE origin (world); -h_i for an assembled weld.
  std::vector<Vec6> end_effector_reactions;
  /// F_i of Eq. 7 as the reference applies it (world, about the EE origin).
  std::vector<Vec6> impedance_wrenches;
  /// EE body accelerations [a of the EE origin; alpha] (world), from Simbody.
  std::vector<Vec6> end_effector_accelerations;
  /// Errors of the Constraint::Weld welds (position and velocity apart); a Weld mobilizer
  /// has none.
  ReferenceConstraintErrors constraint_errors;
  /// max(position, velocity) constraint error: the quantity the integrator projects.
  double constraint_error = 0.0;
  /// Total power of the weld constraint forces (sum over the Constraint::Weld welds); zero for
  /// non-working constraints up to the velocity constraint error.
  double weld_power = 0.0;
};

/// A reusable reference system for one-shot forward dynamics at arbitrary states.
class ReferenceModel {
 public:
  /// Builds the Simbody system for `model` (validated by makeCooperativeModel) with the EE
  /// bodies joined to the object by `grasp_joints`.
  explicit ReferenceModel(const CooperativeModel& model,
                          ReferenceGraspJoints grasp_joints = ReferenceGraspJoints::Constraints);
  ~ReferenceModel();
  /// Moves the Simbody system (the source is left empty).
  ReferenceModel(ReferenceModel&&) noexcept;
  /// Moves the Simbody system (the source is left empty).
  ReferenceModel& operator=(ReferenceModel&&) noexcept;
  ReferenceModel(const ReferenceModel&) = delete;
  ReferenceModel& operator=(const ReferenceModel&) = delete;

  /// The model the system was built from (a copy).
  const CooperativeModel& model() const;

  /// Forward dynamics at (state, input): places the object at `state`, each EE body on its
  /// weld (Eq. 8-9), projects onto the constraint manifold (a no-op for an exactly placed
  /// state), realizes accelerations and reads the results. Throws std::invalid_argument for
  /// a non-finite state, a zero quaternion or inputs not sized for N arms.
  ReferenceEvaluation evaluate(const ObjectState& state, const CooperativeInput& input);
  /// The same, writing into `out` (reuses its vectors).
  void evaluate(const ObjectState& state, const CooperativeInput& input, ReferenceEvaluation& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot forward dynamics of the reference (builds the Simbody system each call; for many
/// states reuse a ReferenceModel). Used by `coop eval`.
ReferenceEvaluation evaluateReference(const CooperativeModel& model, const ObjectState& state,
                                      const CooperativeInput& input);

}  // namespace coop
