#include "coop/control/controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coop/control/environment.hpp"
#include "coop/model/grasp.hpp"

namespace coop::control {

void validate(const ControllerParameters& p, int num_arms) {
  if (!std::isfinite(p.rate) || p.rate <= 0.0)
    throw std::invalid_argument("controller.rate: must be positive");
  validate(p.hic);
  if (!p.constraint_frame.p.allFinite() || std::abs(p.constraint_frame.q.norm() - 1.0) > 1e-9)
    throw std::invalid_argument("constraint frame: needs a finite position and unit quaternion");
  if (p.distribution == LoadDistribution::Weighted) {
    if (static_cast<int>(p.distribution_weights.size()) != num_arms)
      throw std::invalid_argument("controller.distribution_weights: needs one entry per arm (" +
                                  std::to_string(num_arms) + ")");
    for (std::size_t i = 0; i < p.distribution_weights.size(); ++i) {
      const Mat6& W = p.distribution_weights[i];
      const Eigen::LLT<Mat6> llt(W);
      if (!W.allFinite() || (W - W.transpose()).cwiseAbs().maxCoeff() > 1e-12 * W.norm() ||
          llt.info() != Eigen::Success)
        throw std::invalid_argument("controller.distribution_weights[" + std::to_string(i) +
                                    "]: must be symmetric positive definite");
    }
  }
}

ControllerOutput::ControllerOutput(int num_arms)
    : arm_wrenches(num_arms),
      arm_wrenches_stacked(VecX::Zero(6 * num_arms)),
      arm_desired(num_arms) {}

namespace {
std::vector<Vec3> graspPointsInObject(const CooperativeModel& model) {
  std::vector<Vec3> p_O;
  for (const ArmParameters& arm : model.arms) p_O.push_back(arm.grasp.p);
  return p_O;
}
}  // namespace

CentralizedController::CentralizedController(const CooperativeModel& model,
                                             const ControllerParameters& parameters)
    : model_(model),
      parameters_(parameters),
      X_WC_(parameters.constraint_frame),
      period_(1.0 / parameters.rate),
      p_oi_(model.arms.size(), Vec3::Zero()),
      grasp_pseudo_inverse_(graspPointsInObject(model)),
      output_(model.numArms()) {
  validate(parameters_, model_.numArms());
}

void CentralizedController::reset() {
  has_target_ = false;
}

void extrapolateMotion(const Motion& segment, double tau, Motion& out) {
  // Everything read before `out` is written: out may be segment.
  const Vec3 a = segment.acceleration.head<3>();
  const Vec3 alpha = segment.acceleration.tail<3>();
  const Vec3 v = segment.twist.head<3>();
  const Vec3 w = segment.twist.tail<3>();
  out.pose.p = segment.pose.p + tau * v + (0.5 * tau * tau) * a;
  out.pose.q = integrateQuaternion(segment.pose.q, w + (0.5 * tau) * alpha, tau);
  out.twist.head<3>() = v + tau * a;
  out.twist.tail<3>() = w + tau * alpha;
  out.acceleration = segment.acceleration;
}

// Eq. 22 (object model, Eq. 5-6 with the J_e that holds), in force and torque halves.
SpatialForce objectInverseDynamics(const CooperativeModel& model, const ObjectState& state,
                                   const Mat3& R_WO, const SpatialAcceleration& object_acceleration,
                                   const SpatialForce& h_e) {
  const Vec3 w = state.twist.angular();
  // J_o^W x = R_WO J_o R_WO^T x, applied to vectors
  const auto J_o_W = [&](const Vec3& x) -> Vec3 {
    return R_WO * (model.object.inertia * (R_WO.transpose() * x));
  };
  const Vec3 f_e = h_e.linear();
  const Vec3 p_ot = R_WO * model.object.tool.p;
  // H_o xdd + h_g + J_e^T h_e (force), H_o xdd + C_o xd + J_e^T h_e (torque)
  const Vec3 force = model.object.mass * (object_acceleration.linear() - model.gravity) + f_e;
  const Vec3 torque =
      J_o_W(object_acceleration.angular()) + w.cross(J_o_W(w)) + h_e.angular() + p_ot.cross(f_e);
  return SpatialForce(force, torque);
}

const ControllerOutput& CentralizedController::step(double t, const ObjectState& measured,
                                                    const SpatialForce& h_e_measured,
                                                    const ToolReference& reference_C) {
  ControllerOutput& out = output_;

  // 7 (state part). The target object state: the measured one on the first step, otherwise
  // the previous segment extrapolated to t_k.
  if (!has_target_) {
    out.object_target.pose = measured.pose;
    out.object_target.twist = measured.twist;
    out.object_target.acceleration.setZero();
    has_target_ = true;
  } else {
    extrapolateMotion(out.object_target, t - out.t, out.object_target);  // in place
  }
  out.t = t;

  // 1-2. Tool motion from the measured object motion (Eq. 45, 50, 51), into {C} (Eq. 25).
  Motion object_measured;
  object_measured.pose = measured.pose;
  object_measured.twist = measured.twist;
  object_measured.acceleration = out.object_acceleration_target;  // best estimate: last command
  const Mat3 R_WO = measured.pose.q.toRotationMatrix();
  const Vec3 p_ot = R_WO * model_.object.tool.p;
  const Motion tool_W = rigidGraspMotion(object_measured, model_.object.tool, p_ot);
  detail::motionInFrameInto(X_WC_, tool_W, out.tool_C);  // motionInFrame, in place
  out.tool_wrench_C = unrotateSpatial(X_WC_.rotation(), h_e_measured);
  out.tool_error_C = toolPoseError(out.tool_C.pose, reference_C.pose);

  // 3. Eq. 4
  out.tool_acceleration_target_C =
      hybridImpedanceAcceleration(parameters_.hic, out.tool_C, out.tool_wrench_C, reference_C);

  // 4. Eq. 26: {C} -> {W} (Eq. 49), tool -> COM (Eq. 51 with p = p_o - p_t = -p_ot).
  out.tool_acceleration_target = rotateSpatial(X_WC_.rotation(), out.tool_acceleration_target_C);
  out.object_acceleration_target =
      shiftAcceleration(-p_ot, tool_W.twist, out.tool_acceleration_target);

  // 5. Eq. 22
  out.object_wrench_target =
      objectInverseDynamics(model_, measured, R_WO, out.object_acceleration_target, h_e_measured);

  // 6. Eq. 23
  const int n = model_.numArms();
  for (int i = 0; i < n; ++i) p_oi_[i].noalias() = R_WO * model_.arms[i].grasp.p;
  if (parameters_.distribution == LoadDistribution::Weighted)
    applyWeightedGraspPseudoInverse(p_oi_, parameters_.distribution_weights,
                                    out.object_wrench_target, out.arm_wrenches_stacked);
  else
    grasp_pseudo_inverse_.apply(R_WO, p_oi_, out.object_wrench_target, out.arm_wrenches_stacked);
  for (int i = 0; i < n; ++i) out.arm_wrenches[i] = out.arm_wrenches_stacked.segment<6>(6 * i);

  // 7. Eq. 24: the target segment and each arm's desired motion by Eq. 8-10.
  out.object_target.acceleration = out.object_acceleration_target;
  for (int i = 0; i < n; ++i)
    out.arm_desired[i] = rigidGraspMotion(out.object_target, model_.arms[i].grasp);
  return out;
}

void CentralizedController::desiredAt(double t, Motion& desired) const {
  extrapolateMotion(output_.object_target, t - output_.t, desired);
}

void CentralizedController::fillInput(double t, CooperativeInput& input) const {
  desiredAt(t, input.desired);
  for (int i = 0; i < model_.numArms(); ++i) input.arm_wrenches[i] = output_.arm_wrenches[i];
}

}  // namespace coop::control
