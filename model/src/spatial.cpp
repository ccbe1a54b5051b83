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

// Eq. 45
Pose composePose(const Pose& x_AB, const Pose& x_BC) {
  Pose x_AC;
  x_AC.p = x_AB.p + x_AB.q * x_BC.p;
  x_AC.q = x_AB.q * x_BC.q;
  return x_AC;
}

// Eq. 46
SpatialVelocity composeTwist(const Pose& x_AB, const SpatialVelocity& V_AB, const Pose& x_BC,
                             const SpatialVelocity& V_BC) {
  const Mat3 R = x_AB.q.toRotationMatrix();
  const Vec3 p_bc = R * x_BC.p;
  SpatialVelocity V_AC = shiftTwist(p_bc, V_AB);
  V_AC.linear() += R * V_BC.linear();
  V_AC.angular() += R * V_BC.angular();
  return V_AC;
}

namespace {
// Eq. 47 with the factor on the linear Coriolis term as a parameter: 2 holds, 1 is printed.
SpatialAcceleration composeAccelerationImpl(const Pose& x_AB, const SpatialVelocity& V_AB,
                                            const SpatialAcceleration& A_AB, const Pose& x_BC,
                                            const SpatialVelocity& V_BC,
                                            const SpatialAcceleration& A_BC,
                                            double coriolis_factor) {
  const Mat3 R = x_AB.q.toRotationMatrix();
  const Vec3 p_bc = R * x_BC.p;
  const Vec3 w_b = V_AB.angular();
  SpatialAcceleration A_AC = shiftAcceleration(p_bc, V_AB, A_AB);
  const Vec3 v_bc = R * V_BC.linear();
  const Vec3 w_bc = R * V_BC.angular();
  A_AC.linear() += R * A_BC.linear() + coriolis_factor * w_b.cross(v_bc);
  A_AC.angular() += R * A_BC.angular() + w_b.cross(w_bc);
  return A_AC;
}
}  // namespace

// Eq. 47 (form that holds)
SpatialAcceleration composeAcceleration(const Pose& x_AB, const SpatialVelocity& V_AB,
                                        const SpatialAcceleration& A_AB, const Pose& x_BC,
                                        const SpatialVelocity& V_BC,
                                        const SpatialAcceleration& A_BC) {
  return composeAccelerationImpl(x_AB, V_AB, A_AB, x_BC, V_BC, A_BC, 2.0);
}

// Eq. 47 (as printed)
SpatialAcceleration composeAccelerationAsPrinted(const Pose& x_AB, const SpatialVelocity& V_AB,
                                                 const SpatialAcceleration& A_AB, const Pose& x_BC,
                                                 const SpatialVelocity& V_BC,
                                                 const SpatialAcceleration& A_BC) {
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
