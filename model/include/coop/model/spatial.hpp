// Spatial algebra of coop: fixed-size types, skew matrices, unit quaternions, roll-pitch-yaw,
// the orientation error of design §2, and the frame formulas of the paper's Appendix B
// (Eq. 45-51).
//
// Conventions (design §2): world frame {W}, Z up. A pose x = [p; q] holds the position of a
// frame origin and its orientation; quaternions are q = [eta, eps] = [w, x, y, z] in files and
// interfaces (Eigen stores x, y, z, w: convert only with quatFromWxyz / quatToWxyz). A twist is
// [v; w] (velocity of the frame origin, angular velocity), an acceleration [a; alpha], a wrench
// [f; tau] with the torque about the frame origin; all in world components unless a leading
// frame letter says otherwise.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

#include "coop/model/abi.hpp"

namespace coop {

using Vec3 = Eigen::Vector3d;              ///< a 3-vector: position, velocity, force, ...
using Vec4 = Eigen::Vector4d;              ///< a 4-vector: a quaternion in file order [w, x, y, z]
using Vec6 = Eigen::Matrix<double, 6, 1>;  ///< a spatial vector: twist [v; w], wrench [f; tau]
using Mat3 = Eigen::Matrix3d;              ///< a 3 x 3 matrix: rotation, inertia, gain
using Mat6 = Eigen::Matrix<double, 6, 6>;  ///< a 6 x 6 matrix: H, C, D, K of Eq. 13, gains
using Quat = Eigen::Quaterniond;           ///< a unit quaternion (Eigen stores x, y, z, w)

/// A 6-vector in coop's [linear; angular] order with its halves named: the common base of
/// SpatialVelocity (a twist [v; w]), SpatialAcceleration ([a; alpha]) and SpatialForce (a wrench
/// [f; tau]). It is a Vec6, so every Eigen operation applies and a Vec6 expression converts to
/// it, but one kind does not convert to another: passing a wrench where a twist is expected does
/// not compile. Default: zero.
template <class Kind>
class SpatialVector : public Vec6 {
 public:
  SpatialVector() : Vec6(Vec6::Zero()) {}
  /// [linear; angular] from the two parts (3-vector expressions, evaluated into the halves).
  template <class Linear, class Angular>
  SpatialVector(const Eigen::MatrixBase<Linear>& linear,
                const Eigen::MatrixBase<Angular>& angular) {
    head<3>() = linear;
    tail<3>() = angular;
  }
  /// A copy, made as the two halves most producers write (a measured choice:
  /// docs/performance.md, "Store forwarding").
  SpatialVector(const SpatialVector& other) : Vec6() {
    head<3>() = other.template head<3>();
    tail<3>() = other.template tail<3>();
  }
  /// Copy assignment, half by half as the copy.
  SpatialVector& operator=(const SpatialVector& other) {
    head<3>() = other.template head<3>();
    tail<3>() = other.template tail<3>();
    return *this;
  }
  /// From any 6-vector expression (implicit, as Vec6 is).
  template <class Derived>
  SpatialVector(const Eigen::MatrixBase<Derived>& v)
      : Vec6(v) {}  // NOLINT(google-explicit-constructor)
  /// Assigns any 6-vector expression.
  template <class Derived>
  SpatialVector& operator=(const Eigen::MatrixBase<Derived>& v) {
    Vec6::operator=(v);
    return *this;
  }
  /// Not from another kind of spatial vector.
  template <class OtherKind>
  SpatialVector(const SpatialVector<OtherKind>&) = delete;
  template <class OtherKind>
  SpatialVector& operator=(const SpatialVector<OtherKind>&) = delete;

  /// The linear part (3): v, a or f.
  Eigen::VectorBlock<Vec6, 3> linear() { return head<3>(); }
  /// The linear part (3), read-only.
  Eigen::VectorBlock<const Vec6, 3> linear() const { return head<3>(); }
  /// The angular part (3): w, alpha or tau.
  Eigen::VectorBlock<Vec6, 3> angular() { return tail<3>(); }
  /// The angular part (3), read-only.
  Eigen::VectorBlock<const Vec6, 3> angular() const { return tail<3>(); }
};

struct VelocityKind;      ///< tag of SpatialVelocity
struct AccelerationKind;  ///< tag of SpatialAcceleration
struct ForceKind;         ///< tag of SpatialForce
/// A twist [v; w] (6): velocity of a point (the frame origin or the COM named) and angular
/// velocity [m/s, rad/s].
using SpatialVelocity = SpatialVector<VelocityKind>;
/// A spatial acceleration [a; alpha] (6) of a named point [m/s^2, rad/s^2].
using SpatialAcceleration = SpatialVector<AccelerationKind>;
/// A wrench [f; tau] (6) with the torque about a named point [N, N m].
using SpatialForce = SpatialVector<ForceKind>;

/// Pose x_AB = [p_AB; q_AB] of frame {B} in frame {A}: origin position (3, in {A}) and
/// orientation (unit quaternion, R_AB maps {B} components to {A} components).
struct Pose {
  Vec3 p = Vec3::Zero();      ///< p_AB: origin of {B} (3, {A} components) [m]
  Quat q = Quat::Identity();  ///< q_AB: orientation of {B} in {A} (unit)
};

/// Motion of a frame: its pose, twist [v; w] (6) and acceleration [a; alpha] (6), all of the
/// frame origin and in the components of the frame the pose is measured in.
struct Motion {
  Pose pose;                         ///< x: the frame's pose
  SpatialVelocity twist;             ///< xd = [v; w] of the origin (6) [m/s, rad/s]
  SpatialAcceleration acceleration;  ///< xdd = [a; alpha] of the origin (6) [m/s^2, rad/s^2]
};

/// A pose x_AB with its rotation matrix R_AB formed once, for a frame that many products rotate
/// by (a constraint frame, a surface): one type instead of a Pose and a Mat3 passed side by
/// side. Converts from a Pose.
class RigidTransform {
 public:
  RigidTransform() = default;
  /// x_AB and R_AB = R(q_AB) (implicit: every Pose is one).
  RigidTransform(const Pose& x_AB)  // NOLINT(google-explicit-constructor)
      : pose_(x_AB), R_AB_(x_AB.q.toRotationMatrix()) {}

  /// x_AB.
  const Pose& pose() const { return pose_; }
  /// p_AB: the origin of {B} (3, {A} components).
  const Vec3& translation() const { return pose_.p; }
  /// q_AB.
  const Quat& quaternion() const { return pose_.q; }
  /// R_AB (3 x 3): maps {B} components to {A} components.
  const Mat3& rotation() const { return R_AB_; }
  /// ^A p = p_AB + R_AB ^B p: a point given in {B} (Eq. 45's position).
  Vec3 operator*(const Vec3& p_B) const { return pose_.p + R_AB_ * p_B; }
  /// ^B p = R_AB^T (^A p - p_AB): a point given in {A}, in {B} components.
  Vec3 inverseTimes(const Vec3& p_A) const { return R_AB_.transpose() * (p_A - pose_.p); }

 private:
  Pose pose_;
  Mat3 R_AB_ = Mat3::Identity();
};

/// Cross-product matrix: skew(a) * b == a.cross(b).  The paper's S_p (Eq. 14-21).
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return s;
}

/// Quaternion from the file order [w, x, y, z] (no normalization).
inline Quat quatFromWxyz(double w, double x, double y, double z) {
  return Quat(w, x, y, z);
}
/// Quaternion from a 4-vector in file order [w, x, y, z] (no normalization).
inline Quat quatFromWxyz(const Vec4& wxyz) {
  return Quat(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}
/// Quaternion to the file order [w, x, y, z].
inline Vec4 quatToWxyz(const Quat& q) {
  return Vec4(q.w(), q.x(), q.y(), q.z());
}

/// Roll-pitch-yaw (radians) about the fixed axes X, then Y, then Z (design §2):
/// q = qz(yaw) (x) qy(pitch) (x) qx(roll).
Quat quatFromRpy(const Vec3& rpy_rad);
/// The same with angles in degrees, as fixtures store them (keys ending in `_deg`).
Quat quatFromRpyDeg(const Vec3& rpy_deg);

/// Orientation error of q against q_d (design §2): e = 2 sgn(eta_e) eps_e with
/// q_e = q (x) conj(q_d), world frame (3). The rotational spring torque is -kappa e.
/// (Inline: it is in every model evaluation.)
inline Vec3 orientationError(const Quat& q, const Quat& q_d) {
  // q (x) conj(q_d) = (w w_d + v . v_d, w_d v - w v_d - v x v_d), v = vec(q), v_d = vec(q_d)
  const Vec3 v = q.vec(), v_d = q_d.vec();
  const double eta = q.w() * q_d.w() + v.dot(v_d);
  const double twice_sign = eta < 0.0 ? -2.0 : 2.0;
  return twice_sign * (q_d.w() * v - q.w() * v_d - v.cross(v_d));
}

/// Potential of the isotropic rotational spring -kappa e(q, q_d): 4 kappa (1 - |eta_e|).
double rotationalSpringPotential(double kappa, const Quat& q, const Quat& q_d);

/// Pose error [p - p_d; e(q, q_d)] (6), world frame: the paper's (x - x^d).
inline Vec6 poseError(const Pose& x, const Pose& x_d) {
  Vec6 e;
  e.head<3>() = x.p - x_d.p;
  e.tail<3>() = orientationError(x.q, x_d.q);
  return e;
}

/// q / |q|. For |q|^2 = 1 + d within 1e-6 of 1 (a unit quaternion after a few products, or
/// an integrator's stage) by the series 1/sqrt(1 + d) = 1 - d/2 + 3 d^2/8, whose truncation
/// (< 5 |d|^3 / 16 < 1e-18) is below rounding, without a square root and a division.
inline Quat normalizedQuaternion(const Quat& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double n2 = (w * w + x * x) + (y * y + z * z), d = n2 - 1.0;
  const double s = std::abs(d) < 1e-6 ? 1.0 - d * (0.5 - 0.375 * d) : 1.0 / std::sqrt(n2);
  return Quat(s * w, s * x, s * y, s * z);
}

/// Integrate a unit quaternion over dt with a constant world angular velocity w (exact).
/// Inline: it is in every derivative evaluation of the closed loop (docs/performance.md).
/// dq = [cos(theta/2); sin(theta/2) w/|w|], theta = |w| dt; below theta/2 = 1e-2 cos and
/// sin(x)/x from their series (terms to x^8 and x^6: truncation below 1e-21, so the same to
/// rounding, without the two library calls).
inline Quat integrateQuaternion(const Quat& q, const Vec3& w_world, double dt) {
  const double x2 = 0.25 * dt * dt * w_world.squaredNorm();  // half^2
  if (x2 == 0.0) return q;
  double c, s_over_speed;  // cos(half), sin(half) / speed
  if (x2 < 1e-4) {
    // Horner with the reciprocals as constants, not a division per term (docs/performance.md).
    constexpr double k2 = 1.0 / 2.0, k6 = 1.0 / 6.0, k12 = 1.0 / 12.0, k20 = 1.0 / 20.0;
    constexpr double k30 = 1.0 / 30.0, k42 = 1.0 / 42.0, k56 = 1.0 / 56.0;
    c = 1.0 - k2 * x2 * (1.0 - k12 * x2 * (1.0 - k30 * x2 * (1.0 - k56 * x2)));
    s_over_speed = 0.5 * dt * (1.0 - k6 * x2 * (1.0 - k20 * x2 * (1.0 - k42 * x2)));
  } else {
    const double speed = w_world.norm(), half = 0.5 * speed * dt;
    c = std::cos(half);
    s_over_speed = std::sin(half) / speed;
  }
  // dq (x) q = (c q_w - u . q_v, c q_v + q_w u + u x q_v), u = sin(half) w/|w|, in scalars
  const double ux = s_over_speed * w_world.x(), uy = s_over_speed * w_world.y(),
               uz = s_over_speed * w_world.z();
  const double qw = q.w(), qx = q.x(), qy = q.y(), qz = q.z();
  return normalizedQuaternion(
      Quat(c * qw - (ux * qx + uy * qy + uz * qz), c * qx + qw * ux + (uy * qz - uz * qy),
           c * qy + qw * uy + (uz * qx - ux * qz), c * qz + qw * uz + (ux * qy - uy * qx)));
}

// ----------------------------------------------------------------------------------------
// Appendix B. Three frames {A}, {B}, {C}. x_AB is {B} in {A}, x_BC is {C} in {B}. Twists and
// accelerations of {B} in {A} are in {A} components; those of {C} in {B} in {B} components.

/// Eq. 45: ^A x_ac = [^A p_ab + ^A R_B ^B p_bc; ^A q_b (x) ^B q_c].
Pose composePose(const Pose& x_AB, const Pose& x_BC);

/// Eq. 46: ^A xd_ac = [I, -^A p_bc x; 0, I] ^A xd_ab + diag(R_AB, R_AB) ^B xd_bc,
/// with ^A p_bc = R_AB ^B p_bc.
SpatialVelocity composeTwist(const Pose& x_AB, const SpatialVelocity& V_AB, const Pose& x_BC,
                             const SpatialVelocity& V_BC);

/// Eq. 47 in the form that holds:
///   ^A xdd_ac = [I, -^A p_bc x; 0, I] ^A xdd_ab + diag(R, R) ^B xdd_bc
///             + [0, -(w_b x ^A p_bc) x; 0, 0] ^A xd_ab
///             + [2 w_b x R, 0; 0, w_b x R] ^B xd_bc.
/// The print has w_b x R in the upper-left block, which drops half of the Coriolis
/// acceleration 2 w_b x (R ^B v_bc); composeAccelerationAsPrinted evaluates the print so the
/// verification suite can measure the difference.
SpatialAcceleration composeAcceleration(const Pose& x_AB, const SpatialVelocity& V_AB,
                                        const SpatialAcceleration& A_AB, const Pose& x_BC,
                                        const SpatialVelocity& V_BC,
                                        const SpatialAcceleration& A_BC);
/// Eq. 47 exactly as printed (single Coriolis term). For verification only.
SpatialAcceleration composeAccelerationAsPrinted(const Pose& x_AB, const SpatialVelocity& V_AB,
                                                 const SpatialAcceleration& A_AB, const Pose& x_BC,
                                                 const SpatialVelocity& V_BC,
                                                 const SpatialAcceleration& A_BC);

/// Full motion composition (Eq. 45-47): motion of {C} in {A} from that of {B} in {A} and of
/// {C} in {B}.
Motion composeMotion(const Motion& M_AB, const Motion& M_BC);

/// Eq. 48-49, special Case I ({B} not moving in {A}): rotate a twist, an acceleration or a
/// wrench of {C} in {B} (B components) into {A} components: diag(R_AB, R_AB) v (6, the same
/// kind as v_B). (Inline, like the other special cases below: they are in every control step.)
template <class Kind>
inline SpatialVector<Kind> rotateSpatial(const Mat3& R_AB, const SpatialVector<Kind>& v_B) {
  return SpatialVector<Kind>(R_AB * v_B.linear(), R_AB * v_B.angular());
}
/// The inverse of rotateSpatial: diag(R_AB^T, R_AB^T) v (6, the same kind as v_A).
template <class Kind>
inline SpatialVector<Kind> unrotateSpatial(const Mat3& R_AB, const SpatialVector<Kind>& v_A) {
  return SpatialVector<Kind>(R_AB.transpose() * v_A.linear(), R_AB.transpose() * v_A.angular());
}
/// rotateSpatial of an untyped 6-vector (a Vec6 or an Eigen expression): a Vec6.
inline Vec6 rotateSpatial(const Mat3& R_AB, const Vec6& v_B) {
  return (Vec6() << R_AB * v_B.head<3>(), R_AB * v_B.tail<3>()).finished();
}
/// unrotateSpatial of an untyped 6-vector (a Vec6 or an Eigen expression): a Vec6.
inline Vec6 unrotateSpatial(const Mat3& R_AB, const Vec6& v_A) {
  return (Vec6() << R_AB.transpose() * v_A.head<3>(), R_AB.transpose() * v_A.tail<3>()).finished();
}

namespace detail {
/// applyRotatedOperator with the result written into w_A. Not API: the reduced model's fast path
/// uses it where the result is read right after (docs/performance.md, "Store forwarding").
inline void applyRotatedOperatorInto(const Mat3& R_AB, const Mat6& M_B, const Vec6& v_A,
                                     Vec6& w_A) {
  Vec6 v_B, w_B;
  v_B.head<3>().noalias() = R_AB.transpose() * v_A.head<3>();
  v_B.tail<3>().noalias() = R_AB.transpose() * v_A.tail<3>();
  w_B.noalias() = M_B * v_B;
  w_A.head<3>().noalias() = R_AB * w_B.head<3>();
  w_A.tail<3>().noalias() = R_AB * w_B.tail<3>();
}
}  // namespace detail

/// T M T^T v with T = diag(R_AB, R_AB): a 6 x 6 operator given in {B} components (M_B)
/// applied to a twist, wrench or acceleration v_A in {A} components (Eq. 48-49 on both sides);
/// the result is in {A} components (6).
inline Vec6 applyRotatedOperator(const Mat3& R_AB, const Mat6& M_B, const Vec6& v_A) {
  Vec6 w_A;
  detail::applyRotatedOperatorInto(R_AB, M_B, v_A, w_A);
  return w_A;
}

/// Eq. 50, special Case II ({C} fixed in {B}): ^A xd_ac = [I, -p_bc x; 0, I] ^A xd_ab,
/// p_bc = ^A p_bc (3, {A} components).
inline SpatialVelocity shiftTwist(const Vec3& p_bc, const SpatialVelocity& V_AB) {
  return SpatialVelocity(V_AB.linear() + V_AB.angular().cross(p_bc), V_AB.angular());
}
/// Eq. 51, special Case II: ^A xdd_ac = [I, -p_bc x; 0, I] ^A xdd_ab
///                                      + [0, -(w_b x p_bc) x; 0, 0] ^A xd_ab.
inline SpatialAcceleration shiftAcceleration(const Vec3& p_bc, const SpatialVelocity& V_AB,
                                             const SpatialAcceleration& A_AB) {
  const Vec3 w_b = V_AB.angular();
  return SpatialAcceleration(
      A_AB.linear() + A_AB.angular().cross(p_bc) + w_b.cross(w_b.cross(p_bc)), A_AB.angular());
}

/// Wrench shift: a wrench [f; tau] about point c becomes [f; tau + (c - o) x f] about point o;
/// r_oc = c - o (3).  This is the block [I, 0; r_oc x, I] of Eq. 6 (transposed), 11 and 20.
inline SpatialForce shiftWrench(const Vec3& r_oc, const SpatialForce& h_c) {
  return SpatialForce(h_c.linear(), h_c.angular() + r_oc.cross(h_c.linear()));
}

}  // namespace coop
