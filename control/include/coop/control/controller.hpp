// The centralized force/position controller of Fig. 3-4 (design §5). One control step:
//  1. measured object pose and twist, measured h_e (sensor);
//  2. tool motion from the object's by Appendix B (Eq. 45, 50-51 = Eq. 8-10 with the tool
//     frame), into {C} (Eq. 25, Eq. 48-49);
//  3. hybrid impedance (Eq. 4) per axis of {C} -> ^C xdd_t^t;
//  4. back to the object's target acceleration xdd_o^t in {W} (Eq. 26: Eq. 49, then Eq. 51
//     from the tool to the COM);
//  5. inverse dynamics on the object model (Eq. 22):
//       h_o^t = H_o xdd_o^t + C_o xd_o + h_g + J_e^T h_e,  H_o = diag(m_o I, J_o^W),
//       C_o xd_o = [0; w x J_o^W w], h_g = [-m_o g; 0];
//  6. load distribution (Eq. 23): [h_1^d ... h_N^d] = G^+ h_o^t (Moore-Penrose, or weighted);
//  7. kinematic coordination (Eq. 24): a target object state (x_o^t, xd_o^t) that the
//     controller integrates from xdd_o^t, starting at the measured state, mapped to each arm
//     by Eq. 8-10.
// The output for the period [t_k, t_k + T) is the target object motion segment (pose and twist
// at t_k, constant acceleration xdd_o^t) and the held h_i^d: exactly what the plants' arm
// impedance law consumes (CooperativeInput::desired, arm_wrenches). Within the period the
// desired motion is the constant-acceleration extrapolation of the segment (desiredAt), so
// x^d, xd^d, xdd^d are mutually consistent; at t_k + T it equals the next step's target state.
//
// No heap allocation in step(): every buffer is sized by the constructor.
#pragma once

#include <vector>

#include "coop/control/hybrid_impedance.hpp"
#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"

namespace coop::control {

/// How the object wrench h_o^t is shared among the arms (Eq. 23).
enum class LoadDistribution {
  MoorePenrose,  ///< h^d = G^+ h_o^t with the Moore-Penrose pseudo-inverse of the grasp matrix
  Weighted       ///< the weighted pseudo-inverse with one 6 x 6 SPD weight W_i per arm
};

/// The centralized controller's parameters (the scenario's `controller` section).
struct ControllerParameters {
  double rate = 1000.0;           ///< control rate [Hz] (zero-order hold between steps)
  HybridImpedanceParameters hic;  ///< Eq. 4, per axis of {C}
  Pose constraint_frame;          ///< {C} in {W} (Eq. 35)
  LoadDistribution distribution = LoadDistribution::MoorePenrose;  ///< Eq. 23
  std::vector<Mat6> distribution_weights;  ///< W_i (N, SPD) for LoadDistribution::Weighted
};

/// Throws std::invalid_argument naming the parameter (rate <= 0, bad HIC gains, wrong number
/// of weights or a weight that is not symmetric positive definite).
void validate(const ControllerParameters& parameters, int num_arms);

/// Everything one control step produces (world components unless named _C).
struct ControllerOutput {
  /// Zero wrenches and default motions, sized for `num_arms` arms (N).
  explicit ControllerOutput(int num_arms = 0);

  double t = 0.0;                                  ///< t_k
  Motion tool_C;                                   ///< measured tool motion in {C} (Eq. 25)
  SpatialForce tool_wrench_C;                      ///< measured h_e in {C}
  Vec6 tool_error_C = Vec6::Zero();                ///< [p - p^d; e(q, q^d)] of the tool in {C}
  SpatialAcceleration tool_acceleration_target_C;  ///< ^C xdd_t^t (Eq. 4)
  SpatialAcceleration tool_acceleration_target;    ///< xdd_t^t in {W}
  SpatialAcceleration object_acceleration_target;  ///< xdd_o^t (Eq. 26)
  SpatialForce object_wrench_target;               ///< h_o^t (Eq. 22)
  Motion object_target;                            ///< x_o^t, xd_o^t at t_k and xdd_o^t (Eq. 24)
  std::vector<SpatialForce> arm_wrenches;          ///< h_i^d (Eq. 23), about grasp point i
  VecX arm_wrenches_stacked;                       ///< the same, stacked (6N)
  std::vector<Motion> arm_desired;                 ///< x_i^d, xd_i^d, xdd_i^d (Eq. 24 via Eq. 8-10)
};

/// The centralized force/position controller (Fig. 3-4): one step() per control period runs
/// steps 1-7 of this header's comment (Eq. 4, 22-26). Holds a copy of the model; every buffer
/// is sized by the constructor.
class CentralizedController {
 public:
  /// `model`: the controller's model of the object and grasps (its object mass, inertia, tool
  /// and grasp poses are used; the arm impedances are not). Copied.
  /// @throws std::invalid_argument as validate(parameters, model.numArms()).
  CentralizedController(const CooperativeModel& model, const ControllerParameters& parameters);

  /// Forget the target state: the next step starts it at the measured state.
  void reset();

  /// One control step at t_k [s] (Eq. 4, 22-26): `measured` the object's pose and twist (world,
  /// at the COM), `h_e_measured` the sensed h_e (6, world, about the tool point), `reference_C`
  /// the tool's reference in {C}. Returns the output held until the next step. No heap
  /// allocation.
  const ControllerOutput& step(double t, const ObjectState& measured,
                               const SpatialForce& h_e_measured, const ToolReference& reference_C);

  /// The last step's output (a default one before the first step).
  const ControllerOutput& output() const { return output_; }

  /// The desired object motion at time t in the current period: the constant-acceleration
  /// extrapolation of output().object_target from t_k (no allocation).
  void desiredAt(double t, Motion& desired) const;

  /// Fills the controller's part of the plants' input at time t: desired object motion and
  /// h_i^d (no allocation; `input` sized for N).
  void fillInput(double t, CooperativeInput& input) const;

  /// Replace the force-axis selection S of Eq. 4 (a task supervisor's switch; held until the
  /// next call).
  void setForceAxes(const std::array<bool, 6>& force_axes) {
    parameters_.hic.force_axis = force_axes;
  }

  /// The control period T = 1 / rate [s].
  double period() const { return period_; }
  /// The controller's copy of the model.
  const CooperativeModel& model() const { return model_; }
  /// The parameters, with the force axes of the last setForceAxes().
  const ControllerParameters& parameters() const { return parameters_; }

  /// Grasp points p_oi (world, relative to the COM) at the last measured orientation.
  const std::vector<Vec3>& graspPoints() const { return p_oi_; }

 private:
  CooperativeModel model_;
  ControllerParameters parameters_;
  RigidTransform X_WC_;  ///< the constraint frame {C} (constant)
  double period_;
  bool has_target_ = false;
  std::vector<Vec3> p_oi_;
  RigidGraspPseudoInverse grasp_pseudo_inverse_;  ///< Eq. 23 (Moore-Penrose), precomputed
  ControllerOutput output_;
};

/// The constant-acceleration extrapolation of a motion segment by tau >= 0:
/// p + v tau + a tau^2/2, v + a tau; q rotated by the mean angular velocity w + alpha tau/2
/// over tau (exact for alpha parallel to w); w + alpha tau; acceleration unchanged. `out` may be
/// `segment` (extrapolation in place).
void extrapolateMotion(const Motion& segment, double tau, Motion& out);

/// Eq. 22 on the object model: h_o^t = H_o xdd_o^t + C_o xd_o + h_g + J_e^T h_e (6, world,
/// about the COM), for the object acceleration (6, world) and h_e (6, world, about the tool
/// point). R_WO (3 x 3) is state.pose.q's rotation, formed once by the caller.
SpatialForce objectInverseDynamics(const CooperativeModel& model, const ObjectState& state,
                                   const Mat3& R_WO, const SpatialAcceleration& object_acceleration,
                                   const SpatialForce& h_e);

}  // namespace coop::control
