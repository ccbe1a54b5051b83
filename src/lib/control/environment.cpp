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

namespace {
/// ^C y of the tool point, clipped at 0: the depth below the surface; y_WC = R_WC e_y.
double depthBelowSurface(const Vec3& y_WC, const Vec3& p_WC, const Vec3& p_Wt) {
  return std::max(0.0, y_WC.dot(p_Wt - p_WC));
}
}  // namespace

double depthOfCut(const PeelingEnvironmentParameters& p, const Vec3& p_Wt) {
  return depthBelowSurface(p.surface.q * Vec3::UnitY(), p.surface.p, p_Wt);
}

PeelingEnvironment::PeelingEnvironment(const PeelingEnvironmentParameters& parameters)
    : parameters_(parameters), R_WC_(parameters.surface.q.toRotationMatrix()) {}

// Eq. 36 (DESIGN §6)
void PeelingEnvironment::toolWrench(const Vec3& p_Wt, const Vec3& v, Vec6& h_e) const {
  const PeelingEnvironmentParameters& p = parameters_;
  const double d_m = depthBelowSurface(R_WC_.col(1), p.surface.p, p_Wt);
  if (d_m == 0.0) {
    h_e.setZero();
    return;
  }
  const double vx_C = R_WC_.col(0).dot(v), vz_C = R_WC_.col(2).dot(v);  // tangential, in {C}
  const double speed = std::sqrt(vx_C * vx_C + vz_C * vz_C);
  // On the tool, in {C}:
  const Vec3 force_on_tool_C(-p.force_coefficient * d_m * vx_C, -p.normal_coefficient * d_m * speed,
                             -p.force_coefficient * d_m * vz_C);
  const double torque_on_tool_C_y = -p.torque_coefficient * d_m * speed;  // about ^C y only
  // h_e = -(wrench on the tool), world components.
  h_e.head<3>().noalias() = -(R_WC_ * force_on_tool_C);
  h_e.tail<3>() = -torque_on_tool_C_y * R_WC_.col(1);
}

Vec6 peelingToolWrench(const PeelingEnvironmentParameters& p, const Pose& tool_W,
                       const Vec6& tool_twist_W) {
  Vec6 h_e;
  PeelingEnvironment(p).toolWrench(tool_W.p, tool_twist_W.head<3>(), h_e);
  return h_e;
}

Motion motionInFrame(const Pose& x_WC, const Motion& motion_W) {
  Motion m_C;
  const Quat q_CW = x_WC.q.conjugate();
  m_C.pose.p = pointInFrame(x_WC, motion_W.pose.p);
  m_C.pose.q = q_CW * motion_W.pose.q;
  m_C.twist = unrotateSpatial(x_WC.q, motion_W.twist);                // Eq. 48 inverted
  m_C.acceleration = unrotateSpatial(x_WC.q, motion_W.acceleration);  // Eq. 49 inverted
  return m_C;
}

}  // namespace coop::control
