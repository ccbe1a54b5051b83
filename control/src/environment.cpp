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

void validate(const SpringDamperParameters& p) {
  auto nonNegative = [](double v, const char* what) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(std::string(what) + ": must be a finite number >= 0");
  };
  nonNegative(p.stiffness, "environment.stiffness");
  nonNegative(p.damping, "environment.damping");
  nonNegative(p.viscous_friction, "environment.viscous_friction");
  nonNegative(p.friction_coefficient, "environment.friction_coefficient");
  if (!std::isfinite(p.slip_velocity) || p.slip_velocity <= 0.0)
    throw std::invalid_argument("environment.slip_velocity: must be positive");
}

SpringDamperContact::SpringDamperContact(const Pose& surface,
                                         const SpringDamperParameters& parameters)
    : surface_(surface), parameters_(parameters), R_WC_(surface.q.toRotationMatrix()) {}

// The spring-damper contact law (see the class comment), in {C} then rotated to {W}.
void SpringDamperContact::toolWrench(const Vec3& p_Wt, const Vec3& v_Wt, Vec6& h_e) const {
  const SpringDamperParameters& p = parameters_;
  const Vec3 p_C = R_WC_.transpose() * (p_Wt - surface_.p);
  h_e.setZero();
  if (p_C.y() <= 0.0) return;
  const Vec3 v_C = R_WC_.transpose() * v_Wt;
  const double lambda = std::max(0.0, p.stiffness * p_C.y() + p.damping * v_C.y());
  const Vec3 v_t(v_C.x(), 0.0, v_C.z());
  Vec3 friction_on_tool_C = Vec3::Zero();
  if (p.friction == FrictionLaw::Viscous) {
    friction_on_tool_C = -p.viscous_friction * v_t;
  } else if (p.friction == FrictionLaw::Coulomb) {
    const double v_s = p.slip_velocity;
    friction_on_tool_C =
        (-p.friction_coefficient * lambda / std::sqrt(v_t.squaredNorm() + v_s * v_s)) * v_t;
  }
  const Vec3 force_on_tool_C = friction_on_tool_C - lambda * Vec3::UnitY();
  h_e.head<3>() = -(R_WC_ * force_on_tool_C);
}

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
