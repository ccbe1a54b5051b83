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
  return depthBelowSurface(p.surface.q * Vec3::UnitY(), p.surface.p, p_Wt);
}

PeelingEnvironment::PeelingEnvironment(const PeelingEnvironmentParameters& parameters)
    : parameters_(parameters), R_WC_(parameters.surface.q.toRotationMatrix()) {}

Vec6 peelingToolWrench(const PeelingEnvironmentParameters& p, const Pose& tool_W,
                       const Vec6& tool_twist_W) {
  Vec6 h_e;
  PeelingEnvironment(p).toolWrench(tool_W.p, tool_twist_W.head<3>(), h_e);
  return h_e;
}

void motionInFrame(const Pose& x_WC, const Mat3& R_WC, const Motion& motion_W, Motion& m_C) {
  m_C.pose.p = pointInFrame(x_WC, R_WC, motion_W.pose.p);
  m_C.pose.q = x_WC.q.conjugate() * motion_W.pose.q;
  m_C.twist = unrotateSpatial(R_WC, motion_W.twist);                // Eq. 48 inverted
  m_C.acceleration = unrotateSpatial(R_WC, motion_W.acceleration);  // Eq. 49 inverted
}

Motion motionInFrame(const Pose& x_WC, const Motion& motion_W) {
  Motion m_C;
  motionInFrame(x_WC, x_WC.q.toRotationMatrix(), motion_W, m_C);
  return m_C;
}

}  // namespace coop::control
