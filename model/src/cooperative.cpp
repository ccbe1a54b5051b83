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
// Each algorithm computes what a function of coop::textbook (coop/model/textbook.hpp) computes
// by its direct transcription, and verification/test_model_textbook.cpp holds them equal; the
// comments name that function and derive only the structural tricks. Speed (benchmarks/
// bench_model.cpp, the ratio_guard CTest) comes from:
//  - What depends on the parameters only is computed once, in CooperativeData's constructor
//    (data.constants): J_i in object components (so J_i^W = R_WO J_i^O R_WO^T, no per-arm
//    rotation matrix), the mass moments of the grasp points in {O} (rotated, not re-summed,
//    per evaluation), the sums of d_i, delta_i, k_i, kappa_i, and which parameters are scalar
//    multiples of I (then 3 x 3 products become scalar ones: J_i^W = J_i, S(p) d S(p)^T =
//    d (|p|^2 I - p p^T), S(p) k = S(k p)).
//  - The sums over the arms that Eq. 14-15 need are mass moments of the grasp points, using
//    S(p) S(p)^T = |p|^2 I - p p^T: H22 is one rotated constant, R_WO H22^O R_WO^T, and the
//    Christoffel-consistent C22 is the rotational term of H22 (computeCoriolisMatrix).
//  - Eq. 13 is solved without a factorization per evaluation: H = T H^O T^T with a constant
//    H^O (InertiaInverse), inverted once.
//  - forwardAccelerationMatrixFree forms the products C xd, D xd, K (x_o - x_o^d) as wrenches
//    without the matrices.
// The measured micro-optimizations (Mat3Accumulator, halves, locals) are explained in
// docs/performance.md.

namespace {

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

/// Christoffel-consistent rotational velocity matrix of one body with world inertia J:
/// (1/2)(S(w) J - J S(w) - S(J w)); times w it gives w x J w, and Jdot - 2 (this) = S(J w).
Mat3 rotationalCoriolis(const Mat3& J, const Vec3& w) {
  const Mat3 SwJ = skewTimes(w, J);
  return 0.5 * (SwJ + SwJ.transpose() - skew(J * w));  // J S(w) = -(S(w) J)^T, J symmetric
}

/// A 3 x 3 sum kept in scalars (registers), not in an Eigen Mat3 on the stack (a measured
/// micro-optimization: docs/performance.md).
struct Mat3Accumulator {
  double m[3][3] = {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
  void set(const Mat3& a) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = a(i, j);
  }
  void add(const Mat3& a) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] += a(i, j);
  }
  void add(const double (&a)[3][3]) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] += a[i][j];
  }
  /// += S(a) A, column j = a x A_j; A given by its entries A(i, j) (a Mat3, or a lambda).
  template <class Entries>
  void addSkewTimes(const Vec3& a, const Entries& A) {
    for (int j = 0; j < 3; ++j) {
      m[0][j] += a[1] * A(2, j) - a[2] * A(1, j);
      m[1][j] += a[2] * A(0, j) - a[0] * A(2, j);
      m[2][j] += a[0] * A(1, j) - a[1] * A(0, j);
    }
  }
  void addSkew(const Vec3& a) {  // += S(a)
    m[0][1] -= a[2], m[0][2] += a[1], m[1][0] += a[2];
    m[1][2] -= a[0], m[2][0] -= a[1], m[2][1] += a[0];
  }
  template <class Block>
  void store(Block&& out) const {
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) out(i, j) = m[i][j];
  }
  template <class Block>
  void storeTransposed(Block&& out) const {
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) out(i, j) = m[j][i];
  }
};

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

}  // namespace

ScalarOrMatrix3::ScalarOrMatrix3(const Mat3& m) : matrix_(m), scalar_(m(0, 0)) {
  is_scalar_ = m(1, 1) == scalar_ && m(2, 2) == scalar_ && m(0, 1) == 0.0 && m(0, 2) == 0.0 &&
               m(1, 0) == 0.0 && m(1, 2) == 0.0 && m(2, 0) == 0.0 && m(2, 1) == 0.0;
}

CooperativeData::CooperativeData(const CooperativeModel& model) : arms(model.arms.size()) {
  ModelConstants& c = constants;
  c.arms.resize(model.arms.size());
  c.total_mass = model.object.mass;
  c.object_inertia = ScalarOrMatrix3(model.object.inertia);
  for (std::size_t i = 0; i < model.arms.size(); ++i) {
    const ArmParameters& arm = model.arms[i];
    ArmConstants& a = c.arms[i];
    a.inertia = ScalarOrMatrix3(arm.inertia);
    a.damping = ScalarOrMatrix3(arm.damping);
    a.stiffness = ScalarOrMatrix3(arm.stiffness);
    a.rot_damping = ScalarOrMatrix3(arm.rot_damping);
    a.rot_stiffness = ScalarOrMatrix3(arm.rot_stiffness);
    if (a.inertia.isScalar()) {
      a.inertia_O = arm.inertia;
    } else {
      rotateSymmetric(arm.grasp.q.toRotationMatrix(), arm.inertia, a.inertia_O);
    }
    const Vec3& p = arm.grasp.p;
    const Vec3 mp = arm.mass * p;
    c.total_mass += arm.mass;
    c.mass_moment_O += mp;
    c.mass_second_moment_O.noalias() += mp * p.transpose();
    c.arm_inertia_sum_O += a.inertia_O;
    if (a.damping.isScalar()) {
      const double d = a.damping.scalar();
      c.damping_moment_O += d * p;
      // d (|p|^2 I - p p^T) = d S(p) S(p)^T
      c.damping_inertia_O.noalias() -= (d * p) * p.transpose();
      c.damping_inertia_O.diagonal().array() += d * p.squaredNorm();
      c.has_scalar_damping = c.has_scalar_damping || d != 0.0;
    } else {
      c.has_matrix_damping = true;
    }
    if (a.stiffness.isScalar()) {
      c.stiffness_moment_O += a.stiffness.scalar() * p;
    } else {
      c.has_matrix_stiffness = true;
    }
    c.damping_sum += arm.damping;
    c.rot_damping_sum += arm.rot_damping;
    c.stiffness_sum += arm.stiffness;
    c.rot_stiffness_sum += arm.rot_stiffness;
  }
  // exactly symmetric, as rotateSymmetric expects
  const auto symmetrize = [](Mat3& m) { m = 0.5 * (m + m.transpose()).eval(); };
  symmetrize(c.mass_second_moment_O);
  symmetrize(c.damping_inertia_O);
  symmetrize(c.arm_inertia_sum_O);
  c.inertia_sum_O = model.object.inertia + c.arm_inertia_sum_O;
  symmetrize(c.inertia_sum_O);
  // Eq. 14's H22 at R_WO = I: J_o + sum_i (J_i + m_i (|p|^2 I - p p^T))
  c.H22_O = c.inertia_sum_O - c.mass_second_moment_O;
  c.H22_O.diagonal().array() += c.mass_second_moment_O.trace();
  // (H^O)^-1: Eq. 14 at R_WO = I, inverted once.
  const ObjectState at_identity;
  const CooperativeInput no_input(model.numArms());
  computeArmKinematics(model, *this, at_identity, no_input);
  computeInertiaMatrix(model, *this);
  const Eigen::LLT<Mat6> factorization(H);
  llt.H_O_inverse = factorization.solve(Mat6::Identity());
  llt.H_O_inverse = 0.5 * (llt.H_O_inverse + llt.H_O_inverse.transpose()).eval();
}

// Eq. 8 (grasp points of the actual and the desired object: textbook::graspPoint), the pose
// error and the sums over the arms that Eq. 14-18 need.
void computeArmKinematics(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  const ModelConstants& c = data.constants;
  // R and R_d used from locals, not read back from data (docs/performance.md)
  const Mat3 R = state.pose.q.toRotationMatrix();
  const Mat3 R_d = input.desired.pose.q.toRotationMatrix();
  data.R_WO = R;
  data.R_WOd = R_d;
  data.llt.R_WO = R;
  data.p_ot.noalias() = R * model.object.tool.p;
  data.pose_error = poseError(state.pose, input.desired.pose);
  data.mass_moment.noalias() = R * c.mass_moment_O;
  const int n = model.numArms();
  for (int i = 0; i < n; ++i) {
    const Vec3& p_O = model.arms[i].grasp.p;
    data.arms[i].p_oi.noalias() = R * p_O;            // Eq. 8
    data.arms[i].p_oi_desired.noalias() = R_d * p_O;  // Eq. 8 on the desired object
  }
}

namespace {

/// Force part of M_i a + D_i v: m_i a + d_i v (Eq. 7 with a = a_i^d, v = v_i^d - v_i; Eq. 18
/// with a = a_i^d, v = v_i^d).
inline Vec3 armInertiaDampingForce(const ArmParameters& arm, const ArmConstants& ac,
                                   const Vec3& acceleration, const Vec3& velocity) {
  return arm.mass * acceleration + ac.damping * velocity;
}

}  // namespace

// Eq. 8-10 for each EE, actual and desired (textbook::armMotion, textbook::desiredArmMotion),
// and F_i of Eq. 7 (textbook::impedanceForce).
void computeArmMotions(const CooperativeModel& model, CooperativeData& data,
                       const ObjectState& state, const CooperativeInput& input) {
  const ModelConstants& c = data.constants;
  const Mat3& R = data.R_WO;
  if (c.object_inertia.isScalar()) {
    data.J_o_W = c.object_inertia.matrix();
  } else {
    rotateSymmetric(R, model.object.inertia, data.J_o_W);
  }
  // The EE orientation error equals the object's: q_i (x) conj(q_i^d) =
  // q_o ^O q_i conj(^O q_i) conj(q_o^d) = q_o (x) conj(q_o^d), so e(q_i, q_i^d) = e(q_o, q_o^d).
  const Vec3 e_o = data.pose_error.tail<3>();
  const Vec3 v = state.twist.linear(), w = state.twist.angular();
  const Vec3 v_d = input.desired.twist.linear(), w_d = input.desired.twist.angular();
  const Vec3 a_d = input.desired.acceleration.linear();
  const Vec3 alpha_d = input.desired.acceleration.angular();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const ArmConstants& ac = c.arms[i];
    ArmData& a = data.arms[i];
    const Vec3& p = a.p_oi;
    const Vec3& p_d = a.p_oi_desired;
    const Vec3 u = w.cross(p);
    a.actual.pose.p = state.pose.p + p;            // Eq. 8
    a.actual.pose.q = state.pose.q * arm.grasp.q;  // Eq. 8
    a.actual.twist.linear() = v + u;               // Eq. 9
    a.actual.twist.angular() = w;
    // J_i^W = R_WXi J_i R_WXi^T = R_WO J_i^O R_WO^T
    if (ac.inertia.isScalar()) {
      a.J_W = ac.inertia_O;
    } else {
      rotateSymmetric(R, ac.inertia_O, a.J_W);
    }
    // Eq. 8-10 on the desired object (rigidGraspMotion with R_WO^d computed once)
    const Vec3 u_d = w_d.cross(p_d);
    a.desired.pose.p = input.desired.pose.p + p_d;
    a.desired.pose.q = input.desired.pose.q * arm.grasp.q;
    a.desired.twist.linear() = v_d + u_d;
    a.desired.twist.angular() = w_d;
    a.desired.acceleration.linear() = a_d + alpha_d.cross(p_d) + w_d.cross(u_d);
    a.desired.acceleration.angular() = alpha_d;
    a.velocity_bias.linear() = w.cross(u);  // Eq. 10, velocity term
    a.velocity_bias.angular().setZero();
    a.gyroscopic.linear().setZero();
    if (ac.inertia.isScalar()) {
      a.gyroscopic.angular().setZero();  // w x (J w) = 0 for J = j I
    } else {
      a.gyroscopic.angular() = w.cross(a.J_W * w);
    }
    a.spring_wrench.linear() = ac.stiffness * (a.desired.pose.p - a.actual.pose.p);
    a.spring_wrench.angular() = -(ac.rot_stiffness * e_o);  // -kappa_i e(q_i, q_i^d)
    // Eq. 7: F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + K_i (x_i^d - x_i) + h_i^d + h~_i
    const SpatialForce& h_d = input.arm_wrenches[i];
    const SpatialForce& h_t = input.arm_disturbances[i];
    a.impedance_force.linear() =
        armInertiaDampingForce(arm, ac, a.desired.acceleration.linear(),
                               a.desired.twist.linear() - a.actual.twist.linear()) +
        a.spring_wrench.linear() + h_d.linear() + h_t.linear();
    a.impedance_force.angular() = a.J_W * alpha_d + ac.rot_damping * (w_d - w) +
                                  a.spring_wrench.angular() + h_d.angular() + h_t.angular();
  }
}

// Eq. 14 (textbook::inertiaMatrix): H21 = sum m_i S_pi, H22 = J_o + sum_i (m_i S_pi S_pi^T + J_i).
// Every term rotates with the object (S_pi S_pi^T = R_WO S(^O p_oi) S(^O p_oi)^T R_WO^T, J^W = R_WO
// J^O R_WO^T), so H22 = R_WO H22^O R_WO^T with the constant H22^O.
void computeInertiaMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ModelConstants& c = data.constants;
  const Mat3 H21 = skew(data.mass_moment);
  Mat3 H22;
  rotateSymmetric(data.R_WO, c.H22_O, H22);
  data.H.block<3, 3>(0, 0) = c.total_mass * Mat3::Identity();
  data.H.block<3, 3>(3, 0) = H21;
  data.H.block<3, 3>(0, 3) = H21.transpose();
  data.H.block<3, 3>(3, 3) = H22;
  (void)model;
}

// Eq. 15, Christoffel-consistent, with the gyroscopic terms of every body
// (textbook::coriolisMatrix):
// C12 = sum m_i d/dt(S_pi)^T = -S(w x sum m_i p_oi),
// C22 = sum S_pi m_i d/dt(S_pi)^T + rotC(J_o + sum J_i) = -S(w) P + rotC(J), P = sum m_i p_oi
// p_oi^T, J = J_o + sum J_i. With H22 = J + tr(P) I - P and the identity
// S(w) A + A S(w) = S(tr(A) w - A w) (A symmetric), -S(w) P = rotC(tr(P) I - P), so
// C22 = rotC(H22): the rotational term of one body whose {O} inertia H22^O is constant.
void computeCoriolisMatrix(const CooperativeModel& model, CooperativeData& data,
                           const ObjectState& state) {
  const Vec3 w = state.twist.angular();
  const Mat3 H22 = data.H.block<3, 3>(3, 3);
  data.C.block<6, 3>(0, 0).setZero();
  const Vec3 b = w.cross(data.mass_moment);
  data.C.block<3, 3>(0, 3) = -skew(b);
  data.C.block<3, 3>(3, 3) = rotationalCoriolis(H22, w);
  (void)model;
}

// Eq. 15 as printed (textbook::coriolisMatrixAsPrinted): C12 = sum m_i S_w S_pi^T = S_w S(sum m_i
// p_oi)^T, C22 = C_o22 + sum S_pi m_i S_w S_pi^T = S_w J_o + S(sum m_i (w . p_oi) p_oi).
void computeCoriolisMatrixAsPrinted(const CooperativeModel& model, CooperativeData& data,
                                    const ObjectState& state) {
  const Vec3 w = state.twist.angular();
  const Mat3 Sw = skew(w);
  Mat3 J_o_W, mass_second_moment;
  rotateSymmetric(data.R_WO, model.object.inertia, J_o_W);
  rotateSymmetric(data.R_WO, data.constants.mass_second_moment_O, mass_second_moment);
  data.C_as_printed.block<6, 3>(0, 0).setZero();
  data.C_as_printed.block<3, 3>(0, 3).noalias() = Sw * skew(data.mass_moment).transpose();
  data.C_as_printed.block<3, 3>(3, 3).noalias() = Sw * J_o_W;  // C_o22
  data.C_as_printed.block<3, 3>(3, 3) += skew(mass_second_moment * w);
}

// Eq. 16 (textbook::dampingMatrix): D11 = sum d_i, D21 = sum S_pi d_i, D22 = sum (S_pi d_i S_pi^T +
// delta_i). For d_i = d I: S d S^T = d (|p|^2 I - p p^T) and S d = S(d p), summed over those arms
// as the rotated constants R_WO (sum d_i ^O p_oi) and R_WO (sum d_i (|^O p_oi|^2 I - ^O p_oi ^O
// p_oi^T)) R_WO^T.
void computeDampingMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ModelConstants& c = data.constants;
  // D21 and D22 accumulate in scalars (see Mat3Accumulator).
  Mat3Accumulator D21, D22;
  D22.set(c.rot_damping_sum);
  if (c.has_scalar_damping) {
    Mat3 inertia;  // R_WO (sum d_i S(^O p_oi) S(^O p_oi)^T) R_WO^T
    rotateSymmetric(data.R_WO, c.damping_inertia_O, inertia);
    D21.addSkew(data.R_WO * c.damping_moment_O);
    D22.add(inertia);
  }
  if (c.has_matrix_damping) {
    for (int i = 0; i < model.numArms(); ++i) {
      if (c.arms[i].damping.isScalar()) continue;
      const Vec3& p = data.arms[i].p_oi;
      Mat3Accumulator Sd;  // S_pi d_i
      Sd.addSkewTimes(p, c.arms[i].damping.matrix());
      D21.add(Sd.m);
      // S d S^T = S (S d)^T (d symmetric)
      D22.addSkewTimes(p, [&Sd](int r, int j) { return Sd.m[j][r]; });
    }
  }
  data.D.block<3, 3>(0, 0) = c.damping_sum;
  D21.store(data.D.block<3, 3>(3, 0));
  D21.storeTransposed(data.D.block<3, 3>(0, 3));
  D22.store(data.D.block<3, 3>(3, 3));
}

// Eq. 17 (textbook::stiffnessMatrix): K = [sum k_i, 0; sum S_pi k_i, sum kappa_i]; S_pi k_i = S(k_i
// p_oi) for k_i = k I, summed over those arms as S(R_WO sum k_i ^O p_oi).
void computeStiffnessMatrix(const CooperativeModel& model, CooperativeData& data) {
  const ModelConstants& c = data.constants;
  Mat3Accumulator K21;
  K21.addSkew(data.R_WO * c.stiffness_moment_O);
  if (c.has_matrix_stiffness) {
    for (int i = 0; i < model.numArms(); ++i) {
      if (c.arms[i].stiffness.isScalar()) continue;
      K21.addSkewTimes(data.arms[i].p_oi, c.arms[i].stiffness.matrix());  // S_pi k_i
    }
  }
  data.K.block<3, 3>(0, 0) = c.stiffness_sum;
  data.K.block<3, 3>(0, 3).setZero();
  K21.store(data.K.block<3, 3>(3, 0));
  data.K.block<3, 3>(3, 3) = c.rot_stiffness_sum;
}

namespace {

/// Eq. 18-21 arm by arm, the one implementation behind computeInputWrenches (the terms apart)
/// and forwardAccelerationMatrixFree (the terms summed). For each arm it forms the forces at
/// grasp point i: f_xd, the force of Eq. 18 (m_i xdd_i^d + d_i xd_i^d, with xd_i^d, xdd_i^d by
/// Eq. 9-10 on the desired object), and f_r, the force of Eq. 19 (k_i (p_oi - p_oi^d); the
/// orientation part of x_oi - x_oi^d is zero, see computeArmMotions), and calls
/// visit(p_oi, f_xd, f_r, h_i^d, h~_i). A force f at the grasp point is the wrench
/// [f; p_oi x f] about the COM: each term's [I, 0; S_pi, I] of Eq. 18-21. Returns the torque of
/// Eq. 18 that is not such a shift, summed over all arms at once:
/// sum J_i^W alpha^d + delta_i w^d = R_WO (sum J_i^O) R_WO^T alpha^d + (sum delta_i) w^d.
template <class Visit>
Vec3 visitInputForces(const CooperativeModel& model, const CooperativeData& data,
                      const CooperativeInput& input, Visit&& visit) {
  const ModelConstants& c = data.constants;
  const Vec3 v_d = input.desired.twist.linear(), w_d = input.desired.twist.angular();
  const Vec3 a_d = input.desired.acceleration.linear();
  const Vec3 alpha_d = input.desired.acceleration.angular();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmParameters& arm = model.arms[i];
    const ArmConstants& ac = c.arms[i];
    const Vec3& p = data.arms[i].p_oi;
    const Vec3& p_d = data.arms[i].p_oi_desired;
    const Vec3 u_d = w_d.cross(p_d);
    const Vec3 f_xd =
        armInertiaDampingForce(arm, ac, a_d + alpha_d.cross(p_d) + w_d.cross(u_d), v_d + u_d);
    const Vec3 f_r = ac.stiffness * (p - p_d);
    visit(p, f_xd, f_r, input.arm_wrenches[i], input.arm_disturbances[i]);
  }
  return data.R_WO * (c.arm_inertia_sum_O * (data.R_WO.transpose() * alpha_d)) +
         c.rot_damping_sum * w_d;
}

}  // namespace

// Eq. 18-21 (visitInputForces), h_g and J_e^T h_e (Eq. 5-6): textbook::desiredMotionWrench,
// graspSpringWrench, desiredArmWrench, disturbanceWrench, gravityWrench, toolWrenchOnCom.
void computeInputWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input) {
  Vec3 f_xd = Vec3::Zero(), t_xd = Vec3::Zero(), f_r = Vec3::Zero(), t_r = Vec3::Zero();
  Vec3 f_od = Vec3::Zero(), t_od = Vec3::Zero();
  Vec3 f_xt = input.object_disturbance.linear(), t_xt = input.object_disturbance.angular();
  t_xd += visitInputForces(model, data, input,
                           [&](const Vec3& p, const Vec3& f_xd_i, const Vec3& f_r_i,
                               const SpatialForce& h_d, const SpatialForce& h_t) {
                             f_xd += f_xd_i;
                             t_xd += p.cross(f_xd_i);
                             f_r += f_r_i;
                             t_r += p.cross(f_r_i);
                             f_od += h_d.linear();
                             t_od += h_d.angular() + p.cross(h_d.linear());
                             f_xt += h_t.linear();
                             t_xt += h_t.angular() + p.cross(h_t.linear());
                           });
  data.h_xd << f_xd, t_xd;
  data.h_r << f_r, t_r;
  data.h_od << f_od, t_od;
  data.h_x_tilde << f_xt, t_xt;
  data.h_g.linear() = -model.object.mass * model.gravity;
  data.h_g.angular().setZero();
  data.tool_wrench_on_com = shiftWrench(data.p_ot, input.tool_wrench);  // J_e^T h_e
  (void)state;
}

namespace {

/// InertiaInverse::solve with the result stored where it is read next instead of returned (a
/// measured choice of the fast path: docs/performance.md, "Store forwarding").
inline void solveInto(const InertiaInverse& inverse, const Vec6& b, Vec6& x) {
  detail::applyRotatedOperatorInto(inverse.R_WO, inverse.H_O_inverse, b, x);
}

void computeEquation13Terms(const CooperativeModel& model, CooperativeData& data,
                            const ObjectState& state, const CooperativeInput& input) {
  computeArmKinematics(model, data, state, input);
  computeInertiaMatrix(model, data);
  computeCoriolisMatrix(model, data, state);
  computeDampingMatrix(model, data);
  computeStiffnessMatrix(model, data);
  computeInputWrenches(model, data, state, input);
}

// The right side of Eq. 13, h_x^d - h_r + h_o^d - J_e^T h_e + h~_x - h_g - [f; t], with
// [f; t] = C xd + D xd + K (x_o - x_o^d), summed in force and torque halves
// (docs/performance.md).
Vec6 equation13Rhs(const CooperativeData& data, const Vec3& f, const Vec3& t) {
  Vec6 rhs;
  rhs.head<3>() = data.h_xd.linear() - data.h_r.linear() + data.h_od.linear() -
                  data.tool_wrench_on_com.linear() + data.h_x_tilde.linear() - data.h_g.linear() -
                  f;
  rhs.tail<3>() = data.h_xd.angular() - data.h_r.angular() + data.h_od.angular() -
                  data.tool_wrench_on_com.angular() + data.h_x_tilde.angular() -
                  data.h_g.angular() - t;
  return rhs;
}

/// The inputs of Eq. 13's right side summed, h_x^d - h_r + h_o^d + h~_x - h_g - J_e^T h_e, in
/// force and torque halves: computeInputWrenches' terms (visitInputForces), but with one cross
/// product per arm (p_oi x the arm's summed force) instead of one per term.
void inputWrenchSum(const CooperativeModel& model, const CooperativeData& data,
                    const CooperativeInput& input, Vec3& force, Vec3& torque) {
  Vec3 f = input.object_disturbance.linear() - input.tool_wrench.linear() +
           model.object.mass * model.gravity;  // h~_o - J_e^T h_e - h_g (force)
  Vec3 t = input.object_disturbance.angular() - input.tool_wrench.angular() -
           data.p_ot.cross(input.tool_wrench.linear());
  t += visitInputForces(model, data, input,
                        [&](const Vec3& p, const Vec3& f_xd, const Vec3& f_r,
                            const SpatialForce& h_d, const SpatialForce& h_t) {
                          const Vec3 f_i = f_xd - f_r + h_d.linear() + h_t.linear();
                          f += f_i;
                          t += p.cross(f_i) + h_d.angular() + h_t.angular();
                        });
  force = f;
  torque = t;
}

const SpatialAcceleration& solveEquation13(CooperativeData& data, const ObjectState& state) {
  const Vec3 v = state.twist.linear(), w = state.twist.angular();
  const Vec3 e_p = data.pose_error.head<3>(), e_o = data.pose_error.tail<3>();
  // C xd (C has zero left columns), D xd, K (x_o - x_o^d) with K = [K11, 0; K21, K22]
  Vec3 f, t;
  f.noalias() = data.C.block<3, 3>(0, 3) * w;
  t.noalias() = data.C.block<3, 3>(3, 3) * w;
  f.noalias() += data.D.block<3, 3>(0, 0) * v;
  f.noalias() += data.D.block<3, 3>(0, 3) * w;
  t.noalias() += data.D.block<3, 3>(3, 0) * v;
  t.noalias() += data.D.block<3, 3>(3, 3) * w;
  f.noalias() += data.K.block<3, 3>(0, 0) * e_p;
  t.noalias() += data.K.block<3, 3>(3, 0) * e_p;
  t.noalias() += data.K.block<3, 3>(3, 3) * e_o;
  solveInto(data.llt, equation13Rhs(data, f, t), data.acceleration);
  return data.acceleration;
}

}  // namespace

void computeReducedModel(const CooperativeModel& model, CooperativeData& data,
                         const ObjectState& state, const CooperativeInput& input) {
  computeEquation13Terms(model, data, state, input);
  computeArmMotions(model, data, state, input);
}

// Eq. 13 (textbook::forwardAcceleration), solved with InertiaInverse.
const SpatialAcceleration& forwardAcceleration(const CooperativeModel& model, CooperativeData& data,
                                               const ObjectState& state,
                                               const CooperativeInput& input) {
  computeEquation13Terms(model, data, state, input);
  return solveEquation13(data, state);
}

// Eq. 13 (textbook::forwardAcceleration) with C xd, D xd and K (x_o - x_o^d) as wrenches:
//  C xd = [C12 w; C22 w] = [w x (w x b); w x ((J - P) w)] = [w x (w x b); w x (H22 w)]
//    (w x (tr(P) w) = 0), b = sum m_i p_oi, H22 = R_WO H22^O R_WO^T;
//  D xd = sum_i A_i^T diag(d_i, delta_i) A_i xd = [sum d_i v_i; sum p_oi x d_i v_i + delta w],
//    v_i = v + w x p_oi; over the isotropic d_i: sum d_i (w x p_oi) = w x m_d,
//    sum d_i p_oi x v_i = m_d x v + R_WO D^O R_WO^T w, m_d = R_WO sum d_i ^O p_oi,
//    D^O = sum d_i (|^O p_oi|^2 I - ^O p_oi ^O p_oi^T);
//  K e = [K11 e_p; sum p_oi x k_i e_p + K22 e_o], over the isotropic k_i: (R_WO s_k) x e_p.
const SpatialAcceleration& forwardAccelerationMatrixFree(const CooperativeModel& model,
                                                         CooperativeData& data,
                                                         const ObjectState& state,
                                                         const CooperativeInput& input) {
  const ModelConstants& c = data.constants;
  computeArmKinematics(model, data, state, input);
  Vec3 f_in, t_in;
  inputWrenchSum(model, data, input, f_in, t_in);
  const Mat3& R = data.R_WO;
  const Vec3 v = state.twist.linear(), w = state.twist.angular();
  const Vec3 w_O = R.transpose() * w;
  const Vec3 e_p = data.pose_error.head<3>(), e_o = data.pose_error.tail<3>();
  // C xd
  Vec3 f = w.cross(w.cross(data.mass_moment));
  Vec3 t = w.cross(R * (c.H22_O * w_O));
  // D xd
  f += c.damping_sum * v;
  t += c.rot_damping_sum * w;
  if (c.has_scalar_damping) {
    const Vec3 m_d = R * c.damping_moment_O;
    f += w.cross(m_d);
    t += m_d.cross(v) + R * (c.damping_inertia_O * w_O);
  }
  // K e
  f += c.stiffness_sum * e_p;
  t += (R * c.stiffness_moment_O).cross(e_p) + c.rot_stiffness_sum * e_o;
  if (c.has_matrix_damping || c.has_matrix_stiffness) {
    for (int i = 0; i < model.numArms(); ++i) {
      const ArmConstants& ac = c.arms[i];
      const Vec3& p = data.arms[i].p_oi;
      if (!ac.damping.isScalar()) {
        const Vec3 u = ac.damping.matrix() * w.cross(p);  // d_i (v_i - v)
        f += u;
        t += p.cross(u + ac.damping.matrix() * v);
      }
      if (!ac.stiffness.isScalar()) t += p.cross(ac.stiffness.matrix() * e_p);
    }
  }
  Vec6 rhs;
  rhs << f_in - f, t_in - t;
  solveInto(data.llt, rhs, data.acceleration);
  return data.acceleration;
}

// Eq. 38 with Eq. 10 (textbook::forwardDynamics' grasp wrenches): h_i = F_i - M_i (A_i xdd_o + b_i)
// - [0; w x J_i w].
void computeGraspWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const SpatialAcceleration& acceleration) {
  const Vec3 a_o = acceleration.linear(), alpha = acceleration.angular();
  for (int i = 0; i < model.numArms(); ++i) {
    const ArmConstants& ac = data.constants.arms[i];
    ArmData& a = data.arms[i];
    // Eq. 10 (Eq. 51): a_i = a_o + alpha x p_oi + w x (w x p_oi)
    const Vec3 a_i = a_o + alpha.cross(a.p_oi) + a.velocity_bias.linear();
    a.actual.acceleration.linear() = a_i;
    a.actual.acceleration.angular() = alpha;
    a.grasp_wrench.linear() = a.impedance_force.linear() - model.arms[i].mass * a_i;
    const Vec3 J_alpha =
        ac.inertia.isScalar() ? Vec3(ac.inertia.scalar() * alpha) : Vec3(a.J_W * alpha);
    a.grasp_wrench.angular() = a.impedance_force.angular() - J_alpha - a.gyroscopic.angular();
  }
  (void)state;
}

// Eq. 13 and 38 (textbook::forwardDynamics).
const SpatialAcceleration& forwardDynamics(const CooperativeModel& model, CooperativeData& data,
                                           const ObjectState& state,
                                           const CooperativeInput& input) {
  computeReducedModel(model, data, state, input);
  solveEquation13(data, state);
  computeGraspWrenches(model, data, state, data.acceleration);
  return data.acceleration;
}

// Eq. 27
double computeStorageFunction(const CooperativeModel& model, CooperativeData& data,
                              const ObjectState& state) {
  const Vec6& xd = state.twist;
  const Vec6& e = data.pose_error;
  data.storage =
      0.5 * xd.dot(data.H * xd) + 0.5 * e.dot(data.K * e) + state.pose.p.dot(data.h_g.linear());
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
