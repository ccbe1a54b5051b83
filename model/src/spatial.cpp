#include "coop/model/spatial.hpp"

#include <cmath>

namespace coop {

Quat quatFromRpy(const Vec3& rpy_rad) {
  const Quat qx(Eigen::AngleAxisd(rpy_rad.x(), Vec3::UnitX()));
  const Quat qy(Eigen::AngleAxisd(rpy_rad.y(), Vec3::UnitY()));
  const Quat qz(Eigen::AngleAxisd(rpy_rad.z(), Vec3::UnitZ()));
  return qz * qy * qx;
}

Quat quatFromRpyDeg(const Vec3& rpy_deg) {
  return quatFromRpy(rpy_deg * (M_PI / 180.0));
}

Vec3 orientationError(const Quat& q, const Quat& q_d) {
  const Quat q_e = q * q_d.conjugate();
  const double sign = q_e.w() < 0.0 ? -1.0 : 1.0;
  return 2.0 * sign * q_e.vec();
}

double rotationalSpringPotential(double kappa, const Quat& q, const Quat& q_d) {
  const Quat q_e = q * q_d.conjugate();
  return 4.0 * kappa * (1.0 - std::abs(q_e.w()));
}

Vec6 poseError(const Pose& x, const Pose& x_d) {
  Vec6 e;
  e.head<3>() = x.p - x_d.p;
  e.tail<3>() = orientationError(x.q, x_d.q);
  return e;
}

Quat integrateQuaternion(const Quat& q, const Vec3& w_world, double dt) {
  const double angle = w_world.norm() * dt;
  if (angle == 0.0) return q;
  const Quat dq(Eigen::AngleAxisd(angle, w_world.normalized()));
  return (dq * q).normalized();
}

// Eq. 45
Pose composePose(const Pose& x_AB, const Pose& x_BC) {
  Pose x_AC;
  x_AC.p = x_AB.p + x_AB.q * x_BC.p;
  x_AC.q = x_AB.q * x_BC.q;
  return x_AC;
}

// Eq. 46
Vec6 composeTwist(const Pose& x_AB, const Vec6& V_AB, const Pose& x_BC, const Vec6& V_BC) {
  const Mat3 R = x_AB.q.toRotationMatrix();
  const Vec3 p_bc = R * x_BC.p;
  Vec6 V_AC = shiftTwist(p_bc, V_AB);
  V_AC.head<3>() += R * V_BC.head<3>();
  V_AC.tail<3>() += R * V_BC.tail<3>();
  return V_AC;
}

namespace {
// Eq. 47 with the factor on the linear Coriolis term as a parameter: 2 holds, 1 is printed.
Vec6 composeAccelerationImpl(const Pose& x_AB, const Vec6& V_AB, const Vec6& A_AB, const Pose& x_BC,
                             const Vec6& V_BC, const Vec6& A_BC, double coriolis_factor) {
  const Mat3 R = x_AB.q.toRotationMatrix();
  const Vec3 p_bc = R * x_BC.p;
  const Vec3 w_b = V_AB.tail<3>();
  Vec6 A_AC = shiftAcceleration(p_bc, V_AB, A_AB);
  const Vec3 v_bc = R * V_BC.head<3>();
  const Vec3 w_bc = R * V_BC.tail<3>();
  A_AC.head<3>() += R * A_BC.head<3>() + coriolis_factor * w_b.cross(v_bc);
  A_AC.tail<3>() += R * A_BC.tail<3>() + w_b.cross(w_bc);
  return A_AC;
}
}  // namespace

// Eq. 47 (form that holds)
Vec6 composeAcceleration(const Pose& x_AB, const Vec6& V_AB, const Vec6& A_AB, const Pose& x_BC,
                         const Vec6& V_BC, const Vec6& A_BC) {
  return composeAccelerationImpl(x_AB, V_AB, A_AB, x_BC, V_BC, A_BC, 2.0);
}

// Eq. 47 (as printed)
Vec6 composeAccelerationAsPrinted(const Pose& x_AB, const Vec6& V_AB, const Vec6& A_AB,
                                  const Pose& x_BC, const Vec6& V_BC, const Vec6& A_BC) {
  return composeAccelerationImpl(x_AB, V_AB, A_AB, x_BC, V_BC, A_BC, 1.0);
}

// Eq. 45-47
Motion composeMotion(const Motion& M_AB, const Motion& M_BC) {
  Motion M_AC;
  M_AC.pose = composePose(M_AB.pose, M_BC.pose);
  M_AC.twist = composeTwist(M_AB.pose, M_AB.twist, M_BC.pose, M_BC.twist);
  M_AC.acceleration = composeAcceleration(M_AB.pose, M_AB.twist, M_AB.acceleration, M_BC.pose,
                                          M_BC.twist, M_BC.acceleration);
  return M_AC;
}

// Eq. 48-49
Vec6 rotateSpatial(const Quat& q_AB, const Vec6& v_B) {
  const Mat3 R = q_AB.toRotationMatrix();
  Vec6 v_A;
  v_A.head<3>() = R * v_B.head<3>();
  v_A.tail<3>() = R * v_B.tail<3>();
  return v_A;
}

Vec6 unrotateSpatial(const Quat& q_AB, const Vec6& v_A) {
  const Mat3 Rt = q_AB.toRotationMatrix().transpose();
  Vec6 v_B;
  v_B.head<3>() = Rt * v_A.head<3>();
  v_B.tail<3>() = Rt * v_A.tail<3>();
  return v_B;
}

// Eq. 50
Vec6 shiftTwist(const Vec3& p_bc, const Vec6& V_AB) {
  Vec6 V_AC;
  V_AC.head<3>() = V_AB.head<3>() + V_AB.tail<3>().cross(p_bc);
  V_AC.tail<3>() = V_AB.tail<3>();
  return V_AC;
}

// Eq. 51
Vec6 shiftAcceleration(const Vec3& p_bc, const Vec6& V_AB, const Vec6& A_AB) {
  const Vec3 w_b = V_AB.tail<3>();
  Vec6 A_AC;
  A_AC.head<3>() = A_AB.head<3>() + A_AB.tail<3>().cross(p_bc) + w_b.cross(w_b.cross(p_bc));
  A_AC.tail<3>() = A_AB.tail<3>();
  return A_AC;
}

}  // namespace coop
