#include "coop/model/cooperative.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace coop {

// ---------------------------------------------------------------------------------------
// Parameter checks

bool isSymmetric(const Mat3& m) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale;
}

bool isSymmetricPositiveDefinite(const Mat3& m) {
  if (!m.allFinite() || !isSymmetric(m)) return false;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues().minCoeff() > 0.0;
}

bool isSymmetricPositiveSemiDefinite(const Mat3& m) {
  if (!m.allFinite() || !isSymmetric(m)) return false;
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(m, Eigen::EigenvaluesOnly);
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  return eig.eigenvalues().minCoeff() >= -1e-12 * scale;
}

namespace {

void require(bool ok, const std::string& what, const std::string& reason) {
  if (!ok) throw std::invalid_argument(what + ": " + reason);
}

void checkPose(const Pose& x, const std::string& what) {
  require(x.p.allFinite(), what + ".position", "not finite");
  require(x.q.coeffs().allFinite() && std::abs(x.q.norm() - 1.0) <= 1e-9, what + ".orientation",
          "not a unit quaternion");
}

void checkPsd(const Mat3& m, const std::string& what) {
  require(isSymmetricPositiveSemiDefinite(m), what,
          "must be a symmetric positive semi-definite matrix");
}

}  // namespace

CooperativeModel makeCooperativeModel(ObjectParameters object, std::vector<ArmParameters> arms,
                                      const Vec3& gravity) {
  require(std::isfinite(object.mass) && object.mass > 0.0, "object.mass", "must be positive");
  require(isSymmetricPositiveDefinite(object.inertia), "object.inertia",
          "must be a symmetric positive-definite matrix");
  checkPose(object.tool, "object.tool");
  require(!arms.empty(), "arms", "at least one arm is needed");
  require(gravity.allFinite(), "gravity", "not finite");
  for (std::size_t i = 0; i < arms.size(); ++i) {
    const ArmParameters& a = arms[i];
    const std::string at = "arms[" + std::to_string(i) + "]";
    checkPose(a.grasp, at + ".grasp");
    require(std::isfinite(a.mass) && a.mass > 0.0, at + ".impedance.mass", "must be positive");
    require(isSymmetricPositiveDefinite(a.inertia), at + ".impedance.inertia",
            "must be a symmetric positive-definite matrix");
    checkPsd(a.damping, at + ".impedance.damping");
    checkPsd(a.stiffness, at + ".impedance.stiffness");
    checkPsd(a.rot_damping, at + ".impedance.rot_damping");
    checkPsd(a.rot_stiffness, at + ".impedance.rot_stiffness");
  }
  CooperativeModel model;
  model.object = std::move(object);
  model.arms = std::move(arms);
  model.gravity = gravity;
  return model;
}

CooperativeData::CooperativeData(const CooperativeModel& model) : arms(model.arms.size()) {}

// ---------------------------------------------------------------------------------------
// Algorithms
//
// The per-evaluation work is arranged for speed (benchmarks/bench_model.cpp): the sums over the
// arms that Eq. 14-15 need are taken as mass moments of the grasp points, using
// S(p) S(p)^T = |p|^2 I - p p^T and S(p) S(w x p) = (w x p) p^T, and the Christoffel rotational
// term, linear in J, is evaluated once for the sum of all inertias.

namespace {

/// Christoffel-consistent rotational velocity matrix of one body with world inertia J:
/// (1/2)(S(w) J - J S(w) - S(J w)); times w it gives w x J w, and Jdot - 2 (this) = S(J w).
/// Linear in J, so the sum over bodies is this matrix of the summed inertias.
Mat3 rotationalCoriolis(const Mat3& J, const Vec3& w) {
  const Mat3 Sw = skew(w);
  Mat3 SwJ;
  SwJ.noalias() = Sw * J;
  return 0.5 * (SwJ + SwJ.transpose() - skew(J * w));  // J S(w) = -(S(w) J)^T, J symmetric
}

/// R J R^T: a body-frame inertia in world components.
Mat3 rotateInertia(const Mat3& R, const Mat3& J) {
  Mat3 RJ;
  RJ.noalias() = R * J;
  Mat3 J_world;
  J_world.noalias() = RJ * R.transpose();
  return J_world;
}

/// The sums over the arms that Eq. 14-15 share: sum m_i, sum m_i p_oi, sum m_i p_oi p_oi^T and
/// the EE inertias in world components sum J_i^W.
struct ArmMoments {
  double mass = 0.0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  Mat3 inertia = Mat3::Zero();
};

ArmMoments armMoments(const CooperativeModel& model, const CooperativeData& data) {
  ArmMoments s;
  for (int i = 0; i < model.numArms(); ++i) {
    const double m = model.arms[i].mass;
    const ArmData& a = data.arms[i];
    const Vec3 mp = m * a.p_oi;
    s.mass += m;
    s.first += mp;
    s.second.noalias() += mp * a.p_oi.transpose();
    s.inertia += a.J_W;
  }
  return s;
}

}  // namespace

// Eq. 8-10, for the actual and the desired motion of each EE.
void computeArmKinematics(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  data.R_WO = state.pose.q.toRotationMatrix();
  data.J_o_W = rotateInertia(data.R_WO, model.object.inertia);
  data.p_ot.noalias() = data.R_WO * model.object.tool.p;
  data.pose_error = poseError(state.pose, input.desired.pose);
  // The EE orientation error equals the object's: q_i (x) conj(q_i^d) =
  // q_o ^O q_i conj(^O q_i) conj(q_o^d) = q_o (x) conj(q_o^d), so e(q_i, q_i^d) = e(q_o, q_o^d).
  const Vec3 e_o = data.pose_error.tail<3>();
  const Mat3 R_WOd = input.desired.pose.q.toRotationMatrix();
  const Vec3 w = state.twist.tail<3>();
  const int n = model.numArms();
  for (int i = 0; i < n; ++i) {
    const ArmParameters& arm = model.arms[i];
    ArmData& a = data.arms[i];
    a.p_oi.noalias() = data.R_WO * arm.grasp.p;
    a.S_pi = skew(a.p_oi);
    a.actual.pose.p = state.pose.p + a.p_oi;           // Eq. 8
    a.actual.pose.q = state.pose.q * arm.grasp.q;      // Eq. 8
    a.actual.twist = shiftTwist(a.p_oi, state.twist);  // Eq. 9
    a.J_W = rotateInertia(a.actual.pose.q.toRotationMatrix(), arm.inertia);
    // Eq. 8-10 on the desired object (rigidGraspMotion with R_WO^d computed once)
    const Vec3 p_oi_d = R_WOd * arm.grasp.p;
    a.desired.pose.p = input.desired.pose.p + p_oi_d;
    a.desired.pose.q = input.desired.pose.q * arm.grasp.q;
    a.desired.twist = shiftTwist(p_oi_d, input.desired.twist);
    a.desired.acceleration =
        shiftAcceleration(p_oi_d, input.desired.twist, input.desired.acceleration);
    a.velocity_bias.head<3>() = w.cross(w.cross(a.p_oi));  // Eq. 10, velocity term
    a.velocity_bias.tail<3>().setZero();
    a.gyroscopic.head<3>().setZero();
    a.gyroscopic.tail<3>() = w.cross(a.J_W * w);
    a.spring_wrench.head<3>().noalias() = arm.stiffness * (a.desired.pose.p - a.actual.pose.p);
    a.spring_wrench.tail<3>().noalias() = -arm.rot_stiffness * e_o;  // -kappa_i e(q_i, q_i^d)
  }
}

// Eq. 14: H22 = J_o + sum_i (m_i S_pi S_pi^T + J_i) with S S^T = |p|^2 I - p p^T.
void computeInertiaMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ArmMoments s = armMoments(model, data);
  const Mat3 H21 = skew(s.first);  // sum m_i S_pi
  data.H.block<3, 3>(0, 0) = (model.object.mass + s.mass) * Mat3::Identity();
  data.H.block<3, 3>(3, 0) = H21;
  data.H.block<3, 3>(0, 3) = H21.transpose();
  data.H.block<3, 3>(3, 3) =
      data.J_o_W + s.inertia + s.second.trace() * Mat3::Identity() - s.second;
}

// Eq. 15, Christoffel-consistent, with the gyroscopic terms of every body:
// C12 = sum m_i d/dt(S_pi)^T = -S(w x sum m_i p_oi),
// C22 = sum S_pi m_i d/dt(S_pi)^T + rotC(J_o + sum J_i) = -S(w) sum m_i p_oi p_oi^T + rotC(..).
void computeCoriolisMatrix(const CooperativeModel& model, CooperativeData& data,
                           const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  const ArmMoments s = armMoments(model, data);
  data.C.block<6, 3>(0, 0).setZero();
  data.C.block<3, 3>(0, 3) = -skew(w.cross(s.first));
  data.C.block<3, 3>(3, 3).noalias() = rotationalCoriolis(data.J_o_W + s.inertia, w);
  data.C.block<3, 3>(3, 3).noalias() -= skew(w) * s.second;
}

// Eq. 15 as printed: C12 = sum m_i S_w S_pi^T = S_w S(sum m_i p_oi)^T,
// C22 = C_o22 + sum S_pi m_i S_w S_pi^T = S_w J_o + S(sum m_i (w . p_oi) p_oi).
void computeCoriolisMatrixAsPrinted(const CooperativeModel& model, CooperativeData& data,
                                    const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  const Mat3 Sw = skew(w);
  const ArmMoments s = armMoments(model, data);
  data.C_as_printed.block<6, 3>(0, 0).setZero();
  data.C_as_printed.block<3, 3>(0, 3).noalias() = Sw * skew(s.first).transpose();
  data.C_as_printed.block<3, 3>(3, 3).noalias() = Sw * data.J_o_W;  // C_o22
  data.C_as_printed.block<3, 3>(3, 3) += skew(s.second * w);
}

// Eq. 16
void computeDampingMatrix(const CooperativeModel& model, CooperativeData& data) {
  Mat3 D11 = Mat3::Zero(), D21 = Mat3::Zero(), D22 = Mat3::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const ArmData& a = data.arms[i];
    Mat3 Sd;
    Sd.noalias() = a.S_pi * arm.damping;
    D11 += arm.damping;
    D21 += Sd;
    D22.noalias() += Sd * a.S_pi.transpose();
    D22 += arm.rot_damping;
  }
  data.D.block<3, 3>(0, 0) = D11;
  data.D.block<3, 3>(3, 0) = D21;
  data.D.block<3, 3>(0, 3) = D21.transpose();
  data.D.block<3, 3>(3, 3) = D22;
}

// Eq. 17
void computeStiffnessMatrix(const CooperativeModel& model, CooperativeData& data) {
  Mat3 K11 = Mat3::Zero(), K21 = Mat3::Zero(), K22 = Mat3::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    K11 += arm.stiffness;
    K21.noalias() += data.arms[i].S_pi * arm.stiffness;
    K22 += arm.rot_stiffness;
  }
  data.K.block<3, 3>(0, 0) = K11;
  data.K.block<3, 3>(0, 3).setZero();
  data.K.block<3, 3>(3, 0) = K21;
  data.K.block<3, 3>(3, 3) = K22;
}

// Eq. 18-21, h_g, J_e^T h_e (Eq. 5-6), and F_i of Eq. 7.
void computeInputWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  data.h_xd.setZero();
  data.h_r.setZero();
  data.h_od.setZero();
  data.h_x_tilde = input.object_disturbance;
  const Vec3 p_od = input.desired.pose.p;
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    ArmData& a = data.arms[i];
    // Eq. 18: sum_i [m, 0; S m, J] xdd_i^d + [d, 0; S d, delta] xd_i^d, i.e. the wrench
    // M_i xdd_i^d + D_i xd_i^d shifted from the grasp point to the COM.
    Vec6 motion_wrench;
    motion_wrench.head<3>().noalias() =
        arm.mass * a.desired.acceleration.head<3>() + arm.damping * a.desired.twist.head<3>();
    motion_wrench.tail<3>().noalias() =
        a.J_W * a.desired.acceleration.tail<3>() + arm.rot_damping * a.desired.twist.tail<3>();
    data.h_xd += shiftWrench(a.p_oi, motion_wrench);
    // Eq. 19: sum_i [k, 0; S k, kappa] (x_oi - x_oi^d). The orientation part
    // e(q_i, q_i^d) - e(q_o, q_o^d) is zero (see computeArmKinematics).
    const Vec3 dp_oi = a.p_oi - (a.desired.pose.p - p_od);
    Vec6 spring_r;
    spring_r.head<3>().noalias() = arm.stiffness * dp_oi;
    spring_r.tail<3>().setZero();
    data.h_r += shiftWrench(a.p_oi, spring_r);
    // Eq. 20 and 21
    data.h_od += shiftWrench(a.p_oi, input.arm_wrenches[i]);
    data.h_x_tilde += shiftWrench(a.p_oi, input.arm_disturbances[i]);
    // Eq. 7: F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + K_i (x_i^d - x_i) + h_i^d + h~_i
    a.impedance_force =
        motion_wrench + a.spring_wrench + input.arm_wrenches[i] + input.arm_disturbances[i];
    a.impedance_force.head<3>().noalias() -= arm.damping * a.actual.twist.head<3>();
    a.impedance_force.tail<3>().noalias() -= arm.rot_damping * a.actual.twist.tail<3>();
  }
  data.h_g.head<3>() = -model.object.mass * model.gravity;
  data.h_g.tail<3>().setZero();
  data.tool_wrench_on_com = shiftWrench(data.p_ot, input.tool_wrench);  // J_e^T h_e
  (void)state;
}

void computeReducedModel(const CooperativeModel& model, CooperativeData& data,
                         const ObjectState& state, const CooperativeInput& input) {
  computeArmKinematics(model, data, state, input);
  computeInertiaMatrix(model, data);
  computeCoriolisMatrix(model, data, state);
  computeDampingMatrix(model, data);
  computeStiffnessMatrix(model, data);
  computeInputWrenches(model, data, state, input);
}

// Eq. 38 with Eq. 10: h_i = F_i - M_i (A_i xdd_o + b_i) - [0; w x J_i w].
void computeGraspWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const Vec6& acceleration) {
  for (int i = 0; i < model.numArms(); ++i) {
    ArmData& a = data.arms[i];
    a.actual.acceleration = shiftAcceleration(a.p_oi, state.twist, acceleration);
    a.grasp_wrench.head<3>() =
        a.impedance_force.head<3>() - model.arms[i].mass * a.actual.acceleration.head<3>();
    a.grasp_wrench.tail<3>().noalias() =
        a.impedance_force.tail<3>() - a.J_W * a.actual.acceleration.tail<3>();
    a.grasp_wrench -= a.gyroscopic;
  }
}

// Eq. 13 solved for xdd_o.
const Vec6& forwardDynamics(const CooperativeModel& model, CooperativeData& data,
                            const ObjectState& state, const CooperativeInput& input) {
  computeReducedModel(model, data, state, input);
  Vec6 rhs = data.h_xd - data.h_r + data.h_od - data.tool_wrench_on_com + data.h_x_tilde - data.h_g;
  rhs.noalias() -= data.C.rightCols<3>() * state.twist.tail<3>();  // C has zero left columns
  rhs.noalias() -= data.D * state.twist;
  rhs.noalias() -= data.K * data.pose_error;
  data.llt.compute(data.H);
  data.acceleration = data.llt.solve(rhs);
  computeGraspWrenches(model, data, state, data.acceleration);
  return data.acceleration;
}

// Eq. 27
double computeStorageFunction(const CooperativeModel& model, CooperativeData& data,
                              const ObjectState& state) {
  const Vec6& xd = state.twist;
  const Vec6& e = data.pose_error;
  data.storage =
      0.5 * xd.dot(data.H * xd) + 0.5 * e.dot(data.K * e) + state.pose.p.dot(data.h_g.head<3>());
  (void)model;
  return data.storage;
}

// Eq. 6, form that holds
Mat6 toolJacobian(const Vec3& p_ot) {
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = -skew(p_ot);
  return J;
}

// Eq. 6, as printed
Mat6 toolJacobianAsPrinted(const Vec3& p_ot) {
  Mat6 J = Mat6::Identity();
  J.block<3, 3>(0, 3) = skew(p_ot);
  return J;
}

}  // namespace coop
