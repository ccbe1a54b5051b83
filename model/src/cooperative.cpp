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

// ---------------------------------------------------------------------------------------
// Algorithms
//
// The per-evaluation work is arranged for speed (benchmarks/bench_model.cpp):
//  - What depends on the parameters only is computed once, in CooperativeData's constructor
//    (data.constants): J_i in object components (so J_i^W = R_WO J_i^O R_WO^T, no per-arm
//    rotation matrix), the mass moments of the grasp points in {O} (rotated, not re-summed,
//    per evaluation), the sums of d_i, delta_i, k_i, kappa_i, and which parameters are scalar
//    multiples of I (then 3 x 3 products become scalar ones: J_i^W = J_i, S(p) d S(p)^T =
//    d (|p|^2 I - p p^T), S(p) k = S(k p)).
//  - The sums over the arms that Eq. 14-15 need are mass moments of the grasp points, using
//    S(p) S(p)^T = |p|^2 I - p p^T and S(p) S(w x p) = (w x p) p^T; the Christoffel rotational
//    term, linear in J, is evaluated once for the sum of all inertias.
//  - Eq. 13 is solved through the block structure of H (InertiaFactorization): a 3 x 3 Schur
//    complement instead of a 6 x 6 factorization.

namespace {

/// m == s I exactly (then s is set).
bool scalarMultipleOfIdentity(const Mat3& m, double& s) {
  s = m(0, 0);
  return m(1, 1) == s && m(2, 2) == s && m(0, 1) == 0.0 && m(0, 2) == 0.0 && m(1, 0) == 0.0 &&
         m(1, 2) == 0.0 && m(2, 0) == 0.0 && m(2, 1) == 0.0;
}

/// S(a) A, column by column (a x A_j).
inline Mat3 skewTimes(const Vec3& a, const Mat3& A) {
  Mat3 r;
  for (int j = 0; j < 3; ++j) {
    r(0, j) = a[1] * A(2, j) - a[2] * A(1, j);
    r(1, j) = a[2] * A(0, j) - a[0] * A(2, j);
    r(2, j) = a[0] * A(1, j) - a[1] * A(0, j);
  }
  return r;
}

/// R A R^T for a symmetric A: a body-frame inertia (or moment) in world components. The
/// result is exactly symmetric.
inline void rotateSymmetric(const Mat3& R, const Mat3& A, Mat3& out) {
  double T[3][3];  // T = R A
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      T[i][j] = R(i, 0) * A(0, j) + R(i, 1) * A(1, j) + R(i, 2) * A(2, j);
    }
  }
  const auto entry = [&](int i, int j) {
    return T[i][0] * R(j, 0) + T[i][1] * R(j, 1) + T[i][2] * R(j, 2);
  };
  const double o00 = entry(0, 0), o10 = entry(1, 0), o20 = entry(2, 0);
  const double o11 = entry(1, 1), o21 = entry(2, 1), o22 = entry(2, 2);
  out << o00, o10, o20, o10, o11, o21, o20, o21, o22;
}

/// M v for a parameter that is isotropic (scalar s) or not (matrix M).
inline Vec3 apply(bool isotropic, double s, const Mat3& M, const Vec3& v) {
  if (isotropic) return s * v;
  Vec3 r;
  r.noalias() = M * v;
  return r;
}

/// Christoffel-consistent rotational velocity matrix of one body with world inertia J:
/// (1/2)(S(w) J - J S(w) - S(J w)); times w it gives w x J w, and Jdot - 2 (this) = S(J w).
/// Linear in J, so the sum over bodies is this matrix of the summed inertias.
Mat3 rotationalCoriolis(const Mat3& J, const Vec3& w) {
  const Mat3 SwJ = skewTimes(w, J);
  return 0.5 * (SwJ + SwJ.transpose() - skew(J * w));  // J S(w) = -(S(w) J)^T, J symmetric
}

}  // namespace

CooperativeData::CooperativeData(const CooperativeModel& model) : arms(model.arms.size()) {
  ModelConstants& c = constants;
  c.arms.resize(model.arms.size());
  c.total_mass = model.object.mass;
  c.isotropic_object_inertia = scalarMultipleOfIdentity(model.object.inertia, c.object_inertia);
  for (std::size_t i = 0; i < model.arms.size(); ++i) {
    const ArmParameters& arm = model.arms[i];
    ArmConstants& a = c.arms[i];
    a.isotropic_inertia = scalarMultipleOfIdentity(arm.inertia, a.inertia);
    if (a.isotropic_inertia) {
      a.inertia_O = arm.inertia;
    } else {
      rotateSymmetric(arm.grasp.q.toRotationMatrix(), arm.inertia, a.inertia_O);
    }
    a.isotropic_damping = scalarMultipleOfIdentity(arm.damping, a.damping);
    a.isotropic_stiffness = scalarMultipleOfIdentity(arm.stiffness, a.stiffness);
    a.isotropic_rot_damping = scalarMultipleOfIdentity(arm.rot_damping, a.rot_damping);
    a.isotropic_rot_stiffness = scalarMultipleOfIdentity(arm.rot_stiffness, a.rot_stiffness);
    const Vec3 mp = arm.mass * arm.grasp.p;
    c.total_mass += arm.mass;
    c.mass_moment_O += mp;
    c.mass_second_moment_O.noalias() += mp * arm.grasp.p.transpose();
    c.damping_sum += arm.damping;
    c.rot_damping_sum += arm.rot_damping;
    c.stiffness_sum += arm.stiffness;
    c.rot_stiffness_sum += arm.rot_stiffness;
  }
  // exactly symmetric, as rotateSymmetric expects
  c.mass_second_moment_O = 0.5 * (c.mass_second_moment_O + c.mass_second_moment_O.transpose());
}

// H = [M I, B^T; B, H22], B = S(b): S = H22 - (|b|^2 I - b b^T) / M = L D L^T.
void InertiaFactorization::compute(const Mat6& H) {
  mass = H(0, 0);
  moment = Vec3(H(5, 1), H(3, 2), H(4, 0));  // H21 = S(b)
  const double inv_mass = 1.0 / mass;
  Mat3 S = H.block<3, 3>(3, 3);
  S.noalias() += inv_mass * moment * moment.transpose();
  S.diagonal().array() -= inv_mass * moment.squaredNorm();
  // L D L^T of the 3 x 3 SPD S (lower triangle used)
  const double d0 = S(0, 0);
  d_inv[0] = 1.0 / d0;
  const double l10 = S(1, 0) * d_inv[0], l20 = S(2, 0) * d_inv[0];
  const double d1 = S(1, 1) - l10 * S(1, 0);
  d_inv[1] = 1.0 / d1;
  const double s21 = S(2, 1) - l20 * S(1, 0);
  const double l21 = s21 * d_inv[1];
  const double d2 = S(2, 2) - l20 * S(2, 0) - l21 * s21;
  d_inv[2] = 1.0 / d2;
  L << 1.0, 0.0, 0.0, l10, 1.0, 0.0, l20, l21, 1.0;
}

// alpha = S^-1 (r2 - B r1 / M), a = (r1 - B^T alpha) / M, with B x = b x x, B^T x = -b x x.
Vec6 InertiaFactorization::solve(const Vec6& rhs) const {
  const double inv_mass = 1.0 / mass;
  const Vec3 r1 = rhs.head<3>();
  Vec3 y = rhs.tail<3>() - inv_mass * moment.cross(r1);
  y[1] -= L(1, 0) * y[0];  // L z = y
  y[2] -= L(2, 0) * y[0] + L(2, 1) * y[1];
  y = y.cwiseProduct(d_inv);  // D u = z
  y[1] -= L(2, 1) * y[2];     // L^T alpha = u
  y[0] -= L(1, 0) * y[1] + L(2, 0) * y[2];
  Vec6 x;
  x.tail<3>() = y;
  x.head<3>() = inv_mass * (r1 + moment.cross(y));
  return x;
}

// Eq. 8-10, for the actual and the desired motion of each EE.
void computeArmKinematics(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  const ModelConstants& c = data.constants;
  data.R_WO = state.pose.q.toRotationMatrix();
  const Mat3& R = data.R_WO;
  if (c.isotropic_object_inertia) {
    data.J_o_W = c.object_inertia * Mat3::Identity();
  } else {
    rotateSymmetric(R, model.object.inertia, data.J_o_W);
  }
  data.p_ot.noalias() = R * model.object.tool.p;
  data.pose_error = poseError(state.pose, input.desired.pose);
  data.mass_moment.noalias() = R * c.mass_moment_O;
  rotateSymmetric(R, c.mass_second_moment_O, data.mass_second_moment);
  data.inertia_sum = data.J_o_W;
  // The EE orientation error equals the object's: q_i (x) conj(q_i^d) =
  // q_o ^O q_i conj(^O q_i) conj(q_o^d) = q_o (x) conj(q_o^d), so e(q_i, q_i^d) = e(q_o, q_o^d).
  const Vec3 e_o = data.pose_error.tail<3>();
  const Mat3 R_WOd = input.desired.pose.q.toRotationMatrix();
  const Vec3 v = state.twist.head<3>(), w = state.twist.tail<3>();
  const Vec3 v_d = input.desired.twist.head<3>(), w_d = input.desired.twist.tail<3>();
  const Vec3 a_d = input.desired.acceleration.head<3>();
  const Vec3 alpha_d = input.desired.acceleration.tail<3>();
  const int n = model.numArms();
  for (int i = 0; i < n; ++i) {
    const ArmParameters& arm = model.arms[i];
    const ArmConstants& ac = c.arms[i];
    ArmData& a = data.arms[i];
    a.p_oi.noalias() = R * arm.grasp.p;
    const Vec3 p = a.p_oi;
    a.S_pi = skew(p);
    const Vec3 u = w.cross(p);
    a.actual.pose.p = state.pose.p + p;            // Eq. 8
    a.actual.pose.q = state.pose.q * arm.grasp.q;  // Eq. 8
    a.actual.twist.head<3>() = v + u;              // Eq. 9
    a.actual.twist.tail<3>() = w;
    // J_i^W = R_WXi J_i R_WXi^T = R_WO J_i^O R_WO^T
    if (ac.isotropic_inertia) {
      a.J_W = ac.inertia_O;
    } else {
      rotateSymmetric(R, ac.inertia_O, a.J_W);
    }
    data.inertia_sum += a.J_W;
    // Eq. 8-10 on the desired object (rigidGraspMotion with R_WO^d computed once)
    Vec3 p_d;
    p_d.noalias() = R_WOd * arm.grasp.p;
    const Vec3 u_d = w_d.cross(p_d);
    a.desired.pose.p = input.desired.pose.p + p_d;
    a.desired.pose.q = input.desired.pose.q * arm.grasp.q;
    a.desired.twist.head<3>() = v_d + u_d;
    a.desired.twist.tail<3>() = w_d;
    a.desired.acceleration.head<3>() = a_d + alpha_d.cross(p_d) + w_d.cross(u_d);
    a.desired.acceleration.tail<3>() = alpha_d;
    a.velocity_bias.head<3>() = w.cross(u);  // Eq. 10, velocity term
    a.velocity_bias.tail<3>().setZero();
    a.gyroscopic.head<3>().setZero();
    if (ac.isotropic_inertia) {
      a.gyroscopic.tail<3>().setZero();  // w x (J w) = 0 for J = j I
    } else {
      a.gyroscopic.tail<3>() = w.cross(a.J_W * w);
    }
    a.spring_wrench.head<3>() = apply(ac.isotropic_stiffness, ac.stiffness, arm.stiffness,
                                      a.desired.pose.p - a.actual.pose.p);
    // -kappa_i e(q_i, q_i^d)
    a.spring_wrench.tail<3>() =
        -apply(ac.isotropic_rot_stiffness, ac.rot_stiffness, arm.rot_stiffness, e_o);
  }
}

// Eq. 14: H22 = J_o + sum_i (m_i S_pi S_pi^T + J_i) with S S^T = |p|^2 I - p p^T.
void computeInertiaMatrix(const CooperativeModel& model, CooperativeData& data) {
  const Mat3 H21 = skew(data.mass_moment);  // sum m_i S_pi
  const Mat3& second = data.mass_second_moment;
  data.H.block<3, 3>(0, 0) = data.constants.total_mass * Mat3::Identity();
  data.H.block<3, 3>(3, 0) = H21;
  data.H.block<3, 3>(0, 3) = H21.transpose();
  data.H.block<3, 3>(3, 3) = data.inertia_sum - second;
  data.H.block<3, 3>(3, 3).diagonal().array() += second.trace();
  (void)model;
}

// Eq. 15, Christoffel-consistent, with the gyroscopic terms of every body:
// C12 = sum m_i d/dt(S_pi)^T = -S(w x sum m_i p_oi),
// C22 = sum S_pi m_i d/dt(S_pi)^T + rotC(J_o + sum J_i) = -S(w) sum m_i p_oi p_oi^T + rotC(..).
void computeCoriolisMatrix(const CooperativeModel& model, CooperativeData& data,
                           const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  data.C.block<6, 3>(0, 0).setZero();
  data.C.block<3, 3>(0, 3) = -skew(w.cross(data.mass_moment));
  data.C.block<3, 3>(3, 3) =
      rotationalCoriolis(data.inertia_sum, w) - skewTimes(w, data.mass_second_moment);
  (void)model;
}

// Eq. 15 as printed: C12 = sum m_i S_w S_pi^T = S_w S(sum m_i p_oi)^T,
// C22 = C_o22 + sum S_pi m_i S_w S_pi^T = S_w J_o + S(sum m_i (w . p_oi) p_oi).
void computeCoriolisMatrixAsPrinted(const CooperativeModel& model, CooperativeData& data,
                                    const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  const Mat3 Sw = skew(w);
  data.C_as_printed.block<6, 3>(0, 0).setZero();
  data.C_as_printed.block<3, 3>(0, 3).noalias() = Sw * skew(data.mass_moment).transpose();
  data.C_as_printed.block<3, 3>(3, 3).noalias() = Sw * data.J_o_W;  // C_o22
  data.C_as_printed.block<3, 3>(3, 3) += skew(data.mass_second_moment * w);
  (void)model;
}

// Eq. 16: D11 = sum d_i, D21 = sum S_pi d_i, D22 = sum (S_pi d_i S_pi^T + delta_i); for
// d_i = d I: S d S^T = d (|p|^2 I - p p^T) and S d = S(d p).
void computeDampingMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ModelConstants& c = data.constants;
  Mat3 D21 = Mat3::Zero(), D22 = c.rot_damping_sum;
  Vec3 dp_sum = Vec3::Zero();
  double dpp_sum = 0.0;
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmConstants& ac = c.arms[i];
    const Vec3& p = data.arms[i].p_oi;
    if (ac.isotropic_damping) {
      const Vec3 dp = ac.damping * p;
      dp_sum += dp;
      dpp_sum += dp.dot(p);
      D22.noalias() -= dp * p.transpose();
    } else {
      const Mat3 Sd = skewTimes(p, model.arms[i].damping);  // S_pi d_i
      D21 += Sd;
      // S d S^T = S (S d)^T (d symmetric): column j is p x (row j of S d)
      D22 += skewTimes(p, Sd.transpose());
    }
  }
  D21 += skew(dp_sum);
  D22.diagonal().array() += dpp_sum;
  data.D.block<3, 3>(0, 0) = c.damping_sum;
  data.D.block<3, 3>(3, 0) = D21;
  data.D.block<3, 3>(0, 3) = D21.transpose();
  data.D.block<3, 3>(3, 3) = D22;
}

// Eq. 17: K = [sum k_i, 0; sum S_pi k_i, sum kappa_i]; S_pi k_i = S(k_i p_oi) for k_i = k I.
void computeStiffnessMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ModelConstants& c = data.constants;
  Mat3 K21 = Mat3::Zero();
  Vec3 kp_sum = Vec3::Zero();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmConstants& ac = c.arms[i];
    const Vec3& p = data.arms[i].p_oi;
    if (ac.isotropic_stiffness) {
      kp_sum += ac.stiffness * p;
    } else {
      K21 += skewTimes(p, model.arms[i].stiffness);
    }
  }
  K21 += skew(kp_sum);
  data.K.block<3, 3>(0, 0) = c.stiffness_sum;
  data.K.block<3, 3>(0, 3).setZero();
  data.K.block<3, 3>(3, 0) = K21;
  data.K.block<3, 3>(3, 3) = c.rot_stiffness_sum;
}

// Eq. 18-21, h_g, J_e^T h_e (Eq. 5-6), and F_i of Eq. 7.
void computeInputWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  const ModelConstants& c = data.constants;
  Vec3 f_xd = Vec3::Zero(), t_xd = Vec3::Zero(), f_r = Vec3::Zero(), t_r = Vec3::Zero();
  Vec3 f_od = Vec3::Zero(), t_od = Vec3::Zero();
  Vec3 f_xt = input.object_disturbance.head<3>(), t_xt = input.object_disturbance.tail<3>();
  const Vec3 v = state.twist.head<3>(), w = state.twist.tail<3>();
  const Vec3 w_d = input.desired.twist.tail<3>();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const ArmConstants& ac = c.arms[i];
    ArmData& a = data.arms[i];
    const Vec3& p = a.p_oi;
    // Eq. 18: sum_i [m, 0; S m, J] xdd_i^d + [d, 0; S d, delta] xd_i^d, i.e. the wrench
    // M_i xdd_i^d + D_i xd_i^d shifted from the grasp point to the COM.
    const Vec3 v_di = a.desired.twist.head<3>();
    const Vec3 f_m = arm.mass * a.desired.acceleration.head<3>() +
                     apply(ac.isotropic_damping, ac.damping, arm.damping, v_di);
    const Vec3 alpha_d = a.desired.acceleration.tail<3>();
    const Vec3 J_alpha = ac.isotropic_inertia ? Vec3(ac.inertia * alpha_d) : Vec3(a.J_W * alpha_d);
    const Vec3 t_m =
        J_alpha + apply(ac.isotropic_rot_damping, ac.rot_damping, arm.rot_damping, w_d);
    f_xd += f_m;
    t_xd += t_m + p.cross(f_m);
    // Eq. 19: sum_i [k, 0; S k, kappa] (x_oi - x_oi^d) with x_oi - x_oi^d = p_oi - p_oi^d
    // (p_oi^d = p_i^d - p_o^d). The orientation part e(q_i, q_i^d) - e(q_o, q_o^d) is zero
    // (see computeArmKinematics).
    const Vec3 dp_oi = p - (a.desired.pose.p - input.desired.pose.p);
    const Vec3 f_k = apply(ac.isotropic_stiffness, ac.stiffness, arm.stiffness, dp_oi);
    f_r += f_k;
    t_r += p.cross(f_k);
    // Eq. 20 and 21
    const Vec6& h_d = input.arm_wrenches[i];
    const Vec6& h_t = input.arm_disturbances[i];
    f_od += h_d.head<3>();
    t_od += h_d.tail<3>() + p.cross(h_d.head<3>());
    f_xt += h_t.head<3>();
    t_xt += h_t.tail<3>() + p.cross(h_t.head<3>());
    // Eq. 7: F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + K_i (x_i^d - x_i) + h_i^d + h~_i
    a.impedance_force.head<3>() =
        f_m + a.spring_wrench.head<3>() + h_d.head<3>() + h_t.head<3>() -
        apply(ac.isotropic_damping, ac.damping, arm.damping, a.actual.twist.head<3>());
    a.impedance_force.tail<3>() =
        t_m + a.spring_wrench.tail<3>() + h_d.tail<3>() + h_t.tail<3>() -
        apply(ac.isotropic_rot_damping, ac.rot_damping, arm.rot_damping, w);
  }
  data.h_xd << f_xd, t_xd;
  data.h_r << f_r, t_r;
  data.h_od << f_od, t_od;
  data.h_x_tilde << f_xt, t_xt;
  data.h_g.head<3>() = -model.object.mass * model.gravity;
  data.h_g.tail<3>().setZero();
  data.tool_wrench_on_com = shiftWrench(data.p_ot, input.tool_wrench);  // J_e^T h_e
  (void)v;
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
  const Vec3 a_o = acceleration.head<3>(), alpha = acceleration.tail<3>();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmConstants& ac = data.constants.arms[i];
    ArmData& a = data.arms[i];
    // Eq. 10 (Eq. 51): a_i = a_o + alpha x p_oi + w x (w x p_oi)
    const Vec3 a_i = a_o + alpha.cross(a.p_oi) + a.velocity_bias.head<3>();
    a.actual.acceleration.head<3>() = a_i;
    a.actual.acceleration.tail<3>() = alpha;
    a.grasp_wrench.head<3>() = a.impedance_force.head<3>() - model.arms[i].mass * a_i;
    const Vec3 J_alpha = ac.isotropic_inertia ? Vec3(ac.inertia * alpha) : Vec3(a.J_W * alpha);
    a.grasp_wrench.tail<3>() = a.impedance_force.tail<3>() - J_alpha - a.gyroscopic.tail<3>();
  }
  (void)state;
}

// Eq. 13 solved for xdd_o.
const Vec6& forwardDynamics(const CooperativeModel& model, CooperativeData& data,
                            const ObjectState& state, const CooperativeInput& input) {
  computeReducedModel(model, data, state, input);
  Vec6 rhs = data.h_xd - data.h_r + data.h_od - data.tool_wrench_on_com + data.h_x_tilde - data.h_g;
  rhs.noalias() -= data.C.rightCols<3>() * state.twist.tail<3>();  // C has zero left columns
  rhs.noalias() -= data.D * state.twist;
  // K = [K11, 0; K21, K22]
  rhs.head<3>().noalias() -= data.K.block<3, 3>(0, 0) * data.pose_error.head<3>();
  rhs.tail<3>().noalias() -= data.K.block<3, 3>(3, 0) * data.pose_error.head<3>();
  rhs.tail<3>().noalias() -= data.K.block<3, 3>(3, 3) * data.pose_error.tail<3>();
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
