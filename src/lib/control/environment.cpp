#include "coop/control/environment.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coop::control {

void validate(const PeelingEnvironmentParameters& p) {
  auto nonNegative = [](double v, const char* what) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(std::string(what) + ": must be a finite number >= 0");
  };
  nonNegative(p.force_coefficient, "environment.force_coefficient");
  nonNegative(p.torque_coefficient, "environment.torque_coefficient");
  nonNegative(p.normal_coefficient, "environment.normal_coefficient");
  if (!p.surface.p.allFinite() || std::abs(p.surface.q.norm() - 1.0) > 1e-9)
    throw std::invalid_argument("environment.surface: needs a finite position and unit quaternion");
}

double depthOfCut(const PeelingEnvironmentParameters& p, const Vec3& p_Wt) {
  const Vec3 p_Ct = p.surface.q.conjugate() * (p_Wt - p.surface.p);
  return std::max(0.0, p_Ct.y());
}

// Eq. 36 (DESIGN §6)
Vec6 peelingToolWrench(const PeelingEnvironmentParameters& p, const Pose& tool_W,
                       const Vec6& tool_twist_W) {
  const double d_m = depthOfCut(p, tool_W.p);
  Vec6 h_e = Vec6::Zero();
  if (d_m == 0.0) return h_e;
  const Vec3 v_C = p.surface.q.conjugate() * tool_twist_W.head<3>();
  const Vec3 v_tan_C(v_C.x(), 0.0, v_C.z());
  const double speed = v_tan_C.norm();
  // On the tool, in {C}:
  Vec3 force_on_tool_C = -p.force_coefficient * d_m * v_tan_C;
  force_on_tool_C.y() -= p.normal_coefficient * d_m * speed;
  const Vec3 torque_on_tool_C(0.0, -p.torque_coefficient * d_m * speed, 0.0);
  // h_e = -(wrench on the tool), world components.
  h_e.head<3>() = -(p.surface.q * force_on_tool_C);
  h_e.tail<3>() = -(p.surface.q * torque_on_tool_C);
  return h_e;
}

Motion motionInFrame(const Pose& x_WC, const Motion& motion_W) {
  Motion m_C;
  const Quat q_CW = x_WC.q.conjugate();
  m_C.pose.p = q_CW * (motion_W.pose.p - x_WC.p);
  m_C.pose.q = q_CW * motion_W.pose.q;
  m_C.twist = unrotateSpatial(x_WC.q, motion_W.twist);                // Eq. 48 inverted
  m_C.acceleration = unrotateSpatial(x_WC.q, motion_W.acceleration);  // Eq. 49 inverted
  return m_C;
}

}  // namespace coop::control
