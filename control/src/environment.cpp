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
    : parameters_(parameters), X_WC_(parameters.surface) {}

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
    : X_WC_(surface), parameters_(parameters) {}

// The spring-damper contact law (see the class comment), in {C} then rotated to {W}.
SpatialForce SpringDamperContact::toolWrench(const Vec3& p_Wt, const Vec3& v_Wt) const {
  const SpringDamperParameters& p = parameters_;
  const Vec3 p_C = X_WC_.inverseTimes(p_Wt);
  SpatialForce h_e;
  if (p_C.y() <= 0.0) return h_e;
  const Vec3 v_C = X_WC_.rotation().transpose() * v_Wt;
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
  h_e.linear() = -(X_WC_.rotation() * force_on_tool_C);
  return h_e;
}

SpatialForce peelingToolWrench(const PeelingEnvironmentParameters& p, const Pose& tool_W,
                               const SpatialVelocity& tool_twist_W) {
  return PeelingEnvironment(p).toolWrench(tool_W.p, tool_twist_W.linear());
}

}  // namespace coop::control
