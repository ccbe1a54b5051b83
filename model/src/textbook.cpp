#include "coop/model/textbook.hpp"

#include <Eigen/LU>

namespace coop::textbook {

namespace {

/// diag(a, b) of two 3 x 3 blocks.
Mat6 blockDiagonal(const Mat3& a, const Mat3& b) {
  Mat6 m = Mat6::Zero();
  m.block<3, 3>(0, 0) = a;
  m.block<3, 3>(3, 3) = b;
  return m;
}

/// [a, 0; S_p a, b]: the matrices of Eq. 17-19.
Mat6 shiftedBlocks(const Mat3& a, const Mat3& b, const Vec3& p_oi) {
  Mat6 m = Mat6::Zero();
  m.block<3, 3>(0, 0) = a;
  m.block<3, 3>(3, 0) = skew(p_oi) * a;
  m.block<3, 3>(3, 3) = b;
  return m;
}

Vec6 stack(const Vec3& a, const Vec3& b) {
  Vec6 v;
  v << a, b;
  return v;
}

}  // namespace

Vec3 graspPoint(const CooperativeModel& model, const Pose& object, int i) {
  return object.q.toRotationMatrix() * model.arms[i].grasp.p;
}

Mat6 twistMap(const Vec3& p_oi) {
  Mat6 A = Mat6::Identity();
  A.block<3, 3>(0, 3) = skew(p_oi).transpose();
  return A;
}

Mat6 twistMapRate(const Vec3& p_oi, const Vec3& w) {
  Mat6 Adot = Mat6::Zero();
  Adot.block<3, 3>(0, 3) = skew(w.cross(p_oi)).transpose();
  return Adot;
}

Mat3 worldInertia(const Quat& q_WB, const Mat3& J_B) {
  const Mat3 R = q_WB.toRotationMatrix();
  return R * J_B * R.transpose();
}

Mat6 objectInertia(const CooperativeModel& model, const ObjectState& state) {
  return blockDiagonal(model.object.mass * Mat3::Identity(),
                       worldInertia(state.pose.q, model.object.inertia));
}

Mat6 armInertia(const CooperativeModel& model, const ObjectState& state, int i) {
  const ArmParameters& arm = model.arms[i];
  return blockDiagonal(arm.mass * Mat3::Identity(),
                       worldInertia(state.pose.q * arm.grasp.q, arm.inertia));
}

Mat6 armDamping(const CooperativeModel& model, int i) {
  return blockDiagonal(model.arms[i].damping, model.arms[i].rot_damping);
}

// Eq. 14
Mat6 inertiaMatrix(const CooperativeModel& model, const ObjectState& state) {
  Mat6 H = objectInertia(model, state);
  for (int i = 0; i < model.numArms(); ++i) {
    const Mat6 A = twistMap(graspPoint(model, state.pose, i));
    H += A.transpose() * armInertia(model, state, i) * A;
  }
  return H;
}

Mat3 rotationalCoriolis(const Mat3& J_W, const Vec3& w) {
  return 0.5 * (skew(w) * J_W - J_W * skew(w) - skew(J_W * w));
}

// Eq. 15, the form that holds
Mat6 coriolisMatrix(const CooperativeModel& model, const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  Mat6 C = blockDiagonal(Mat3::Zero(),
                         rotationalCoriolis(worldInertia(state.pose.q, model.object.inertia), w));
  for (int i = 0; i < model.numArms(); ++i) {
    const Vec3 p = graspPoint(model, state.pose, i);
    const Mat6 A = twistMap(p);
    const Mat6 M = armInertia(model, state, i);
    const Mat6 C_i = blockDiagonal(Mat3::Zero(), rotationalCoriolis(M.block<3, 3>(3, 3), w));
    C += A.transpose() * M * twistMapRate(p, w) + A.transpose() * C_i * A;
  }
  return C;
}

// Eq. 15, as printed
Mat6 coriolisMatrixAsPrinted(const CooperativeModel& model, const ObjectState& state) {
  const Mat3 S_w = skew(state.twist.tail<3>());
  Mat3 C12 = Mat3::Zero();
  Mat3 C22 = S_w * worldInertia(state.pose.q, model.object.inertia);  // C_o22
  for (int i = 0; i < model.numArms(); ++i) {
    const Mat3 S_p = skew(graspPoint(model, state.pose, i));
    const double m = model.arms[i].mass;
    C12 += m * S_w * S_p.transpose();
    C22 += S_p * m * S_w * S_p.transpose();
  }
  Mat6 C = Mat6::Zero();
  C.block<3, 3>(0, 3) = C12;
  C.block<3, 3>(3, 3) = C22;
  return C;
}

// Eq. 16
Mat6 dampingMatrix(const CooperativeModel& model, const ObjectState& state) {
  Mat3 D11 = Mat3::Zero(), D12 = Mat3::Zero(), D21 = Mat3::Zero(), D22 = Mat3::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const Mat3 S_p = skew(graspPoint(model, state.pose, i));
    D11 += arm.damping;
    D12 += arm.damping * S_p.transpose();
    D21 += S_p * arm.damping;
    D22 += S_p * arm.damping * S_p.transpose() + arm.rot_damping;
  }
  Mat6 D;
  D << D11, D12, D21, D22;
  return D;
}

// Eq. 17
Mat6 stiffnessMatrix(const CooperativeModel& model, const ObjectState& state) {
  Mat6 K = Mat6::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    K += shiftedBlocks(arm.stiffness, arm.rot_stiffness, graspPoint(model, state.pose, i));
  }
  return K;
}

// Eq. 8-10 on the desired object
Motion desiredArmMotion(const CooperativeModel& model, const CooperativeInput& input, int i) {
  const Motion& o = input.desired;
  const Vec3 p_d = graspPoint(model, o.pose, i);
  Motion x;
  x.pose.p = o.pose.p + p_d;
  x.pose.q = o.pose.q * model.arms[i].grasp.q;
  x.twist = twistMap(p_d) * o.twist;
  x.acceleration = twistMap(p_d) * o.acceleration + twistMapRate(p_d, o.twist.tail<3>()) * o.twist;
  return x;
}

// Eq. 8-10
Motion armMotion(const CooperativeModel& model, const ObjectState& state,
                 const Vec6& object_acceleration, int i) {
  const Vec3 p = graspPoint(model, state.pose, i);
  Motion x;
  x.pose.p = state.pose.p + p;
  x.pose.q = state.pose.q * model.arms[i].grasp.q;
  x.twist = twistMap(p) * state.twist;
  x.acceleration =
      twistMap(p) * object_acceleration + twistMapRate(p, state.twist.tail<3>()) * state.twist;
  return x;
}

// Eq. 18
Vec6 desiredMotionWrench(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input) {
  Vec6 h = Vec6::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const Vec3 p = graspPoint(model, state.pose, i);
    const Mat3 J_W = armInertia(model, state, i).block<3, 3>(3, 3);
    const Motion x_d = desiredArmMotion(model, input, i);
    h += shiftedBlocks(arm.mass * Mat3::Identity(), J_W, p) * x_d.acceleration +
         shiftedBlocks(arm.damping, arm.rot_damping, p) * x_d.twist;
  }
  return h;
}

// Eq. 19
Vec6 graspSpringWrench(const CooperativeModel& model, const ObjectState& state,
                       const CooperativeInput& input) {
  Vec6 h = Vec6::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const Vec3 p = graspPoint(model, state.pose, i);
    const Vec3 p_d = graspPoint(model, input.desired.pose, i);
    h += shiftedBlocks(arm.stiffness, arm.rot_stiffness, p) * stack(p - p_d, Vec3::Zero());
  }
  return h;
}

// Eq. 20
Vec6 desiredArmWrench(const CooperativeModel& model, const ObjectState& state,
                      const CooperativeInput& input) {
  Vec6 h = Vec6::Zero();
  for (int i = 0; i < model.numArms(); ++i)
    h += twistMap(graspPoint(model, state.pose, i)).transpose() * input.arm_wrenches[i];
  return h;
}

// Eq. 21
Vec6 disturbanceWrench(const CooperativeModel& model, const ObjectState& state,
                       const CooperativeInput& input) {
  Vec6 h = input.object_disturbance;
  for (int i = 0; i < model.numArms(); ++i)
    h += twistMap(graspPoint(model, state.pose, i)).transpose() * input.arm_disturbances[i];
  return h;
}

Vec6 gravityWrench(const CooperativeModel& model) {
  return stack(-model.object.mass * model.gravity, Vec3::Zero());
}

// Eq. 5-6
Vec6 toolWrenchOnCom(const CooperativeModel& model, const ObjectState& state,
                     const CooperativeInput& input) {
  const Vec3 p_ot = state.pose.q.toRotationMatrix() * model.object.tool.p;
  return toolJacobian(p_ot).transpose() * input.tool_wrench;
}

// Eq. 11-12
MatX graspMatrix(const CooperativeModel& model, const ObjectState& state) {
  const int n = model.numArms();
  MatX G(6, 6 * n);
  for (int i = 0; i < n; ++i)
    G.block<6, 6>(0, 6 * i) = twistMap(graspPoint(model, state.pose, i)).transpose();
  return G;
}

Equation13Terms equation13Terms(const CooperativeModel& model, const ObjectState& state,
                                const CooperativeInput& input) {
  Equation13Terms t;
  t.H = inertiaMatrix(model, state);
  t.C = coriolisMatrix(model, state);
  t.D = dampingMatrix(model, state);
  t.K = stiffnessMatrix(model, state);
  t.h_xd = desiredMotionWrench(model, state, input);
  t.h_r = graspSpringWrench(model, state, input);
  t.h_od = desiredArmWrench(model, state, input);
  t.h_x_tilde = disturbanceWrench(model, state, input);
  t.h_g = gravityWrench(model);
  t.tool_wrench_on_com = toolWrenchOnCom(model, state, input);
  t.pose_error = poseError(state.pose, input.desired.pose);
  return t;
}

// Eq. 13
Vec6 forwardAcceleration(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input) {
  const Equation13Terms t = equation13Terms(model, state, input);
  const Vec6& xd = state.twist;
  const Vec6 rhs = t.h_xd - t.h_r + t.h_od - t.tool_wrench_on_com + t.h_x_tilde - t.h_g - t.C * xd -
                   t.D * xd - t.K * t.pose_error;
  return t.H.partialPivLu().solve(rhs);
}

// Eq. 7
Vec6 impedanceForce(const CooperativeModel& model, const ObjectState& state,
                    const CooperativeInput& input, int i) {
  const ArmParameters& arm = model.arms[i];
  const Motion x = armMotion(model, state, Vec6::Zero(), i);  // pose and twist only
  const Motion x_d = desiredArmMotion(model, input, i);
  const Vec6 e = poseError(x.pose, x_d.pose);  // x_i - x_i^d
  const Vec6 spring = stack(-arm.stiffness * e.head<3>(), -arm.rot_stiffness * e.tail<3>());
  return armInertia(model, state, i) * x_d.acceleration +
         armDamping(model, i) * (x_d.twist - x.twist) + spring + input.arm_wrenches[i] +
         input.arm_disturbances[i];
}

// Eq. 13 and 38
Dynamics forwardDynamics(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input) {
  Dynamics d;
  d.acceleration = forwardAcceleration(model, state, input);
  const Vec3 w = state.twist.tail<3>();
  for (int i = 0; i < model.numArms(); ++i) {
    const Motion x = armMotion(model, state, d.acceleration, i);
    const Mat6 M = armInertia(model, state, i);
    const Vec6 gyroscopic = stack(Vec3::Zero(), w.cross(M.block<3, 3>(3, 3) * w));
    d.impedance_forces.push_back(impedanceForce(model, state, input, i));
    d.grasp_wrenches.push_back(d.impedance_forces.back() - M * x.acceleration - gyroscopic);
  }
  return d;
}

}  // namespace coop::textbook
