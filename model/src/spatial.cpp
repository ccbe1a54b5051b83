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

double rotationalSpringPotential(double kappa, const Quat& q, const Quat& q_d) {
  const Quat q_e = q * q_d.conjugate();
  return 4.0 * kappa * (1.0 - std::abs(q_e.w()));
}

// dq = [cos(theta/2); sin(theta/2) w/|w|], theta = |w| dt; below theta/2 = 1e-2 cos and
// sin(x)/x from their series (terms to x^8 and x^6: truncation below 1e-21, so the same to
// rounding, without the two library calls).
Quat integrateQuaternion(const Quat& q, const Vec3& w_world, double dt) {
  const double x2 = 0.25 * dt * dt * w_world.squaredNorm();  // half^2
  if (x2 == 0.0) return q;
  double c, s_over_speed;  // cos(half), sin(half) / speed
  if (x2 < 1e-4) {
    // Horner with the reciprocals as constants: a division per term is a chain of ~15-cycle
    // divisions (they took 3 % of the paper scenario's time: the controller's desired motion
    // is extrapolated at every derivative evaluation).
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

}  // namespace coop
