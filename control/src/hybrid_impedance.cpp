#include "coop/control/hybrid_impedance.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace coop::control {

void validate(const HybridImpedanceParameters& p) {
  static const char* axis_names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (int j = 0; j < 6; ++j) {
    const std::string at = std::string("axis ") + axis_names[j];
    if (!std::isfinite(p.mass[j]) || p.mass[j] <= 0.0)
      throw std::invalid_argument("hic.mass (" + at + "): must be positive");
    if (!std::isfinite(p.damping[j]) || p.damping[j] < 0.0)
      throw std::invalid_argument("hic.damping (" + at + "): must be >= 0");
    if (!std::isfinite(p.stiffness[j]) || p.stiffness[j] < 0.0)
      throw std::invalid_argument("hic.stiffness (" + at + "): must be >= 0");
  }
}

Vec6 toolPoseError(const Pose& tool_C, const Pose& reference_C) {
  return poseError(tool_C, reference_C);
}

// Eq. 4 (sign of h_e as design §2/§5), per axis with the selection S.
SpatialAcceleration hybridImpedanceAcceleration(const HybridImpedanceParameters& p,
                                                const Motion& tool_C, const SpatialForce& h_e_C,
                                                const ToolReference& reference) {
  const Vec6 e = toolPoseError(tool_C.pose, reference.pose);
  const Vec6 e_dot = tool_C.twist - reference.twist;
  SpatialAcceleration target;
  for (int j = 0; j < 6; ++j) {
    const double spring_or_reference =
        p.force_axis[j] ? -reference.wrench[j]    // force axis: M x'' + D x' = h^d - h_e
                        : p.stiffness[j] * e[j];  // position axis: M e'' + D e' + K e = -h_e
    target[j] = reference.acceleration[j] -
                (p.damping[j] * e_dot[j] + spring_or_reference + h_e_C[j]) / p.mass[j];
  }
  return target;
}

}  // namespace coop::control
