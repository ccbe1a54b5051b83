// Hybrid impedance control (Eq. 4) per axis of the constraint frame {C}.
//
// Axes are [x, y, z, rx, ry, rz] of {C}. A diagonal selection marks each axis as a position
// axis or a force axis. With e = ^C x_t - ^C x_t^d (rotations: coop::orientationError of the
// {C} quaternions) and h_e the wrench the tool exerts on the environment (design §2):
//   position axis:  M_t e'' + D_t e' + K_t e = -h_e
//   force axis:     M_t x'' + D_t (x' - x'^d) = h_t^d - h_e
// Both in one line (Eq. 4 with the sign of h_e that holds for our convention, design §5):
//   ^C xdd_t^t = ^C xdd_t^d - M_t^-1 (D_t (xd - xd^d) + (I - S) K_t e - S h_t^d + h_e),
// S the selection of force axes. The print has "+h_t^d - h_e" inside the bracket, i.e. h_e of
// the environment on the tool (the opposite of Eq. 5's sign).
#pragma once

#include <array>

#include "coop/model/spatial.hpp"

namespace coop::control {

/// Per-axis parameters of Eq. 4 (diagonals of M_t, D_t, K_t and the selection S), in {C}.
struct HybridImpedanceParameters {
  Vec6 mass = Vec6::Ones();       ///< M_t > 0 [kg | kg m^2]
  Vec6 damping = Vec6::Zero();    ///< D_t >= 0 [N s/m | N m s/rad]
  Vec6 stiffness = Vec6::Zero();  ///< K_t >= 0 [N/m | N m/rad], used on position axes only
  std::array<bool, 6> force_axis{{false, false, false, false, false, false}};  ///< S
};

/// Throws std::invalid_argument naming the parameter when M_t <= 0, D_t < 0, K_t < 0 or a
/// value is not finite.
void validate(const HybridImpedanceParameters& parameters);

/// The tool's reference in {C}: x_t^d, xd_t^d, xdd_t^d (position axes) and h_t^d (force axes).
struct ToolReference {
  Pose pose;                         ///< ^C x_t^d
  SpatialVelocity twist;             ///< ^C xd_t^d
  SpatialAcceleration acceleration;  ///< ^C xdd_t^d
  SpatialForce wrench;               ///< ^C h_t^d (wrench the tool shall exert, force axes)
};

/// Tool pose error in {C}: [p - p^d; orientationError(q, q^d)] (6).
Vec6 toolPoseError(const Pose& tool_C, const Pose& reference_C);

/// Eq. 4: target tool acceleration ^C xdd_t^t (6) from the measured tool pose and twist in {C}
/// (`tool_C.acceleration` is not used), the measured h_e in {C} and the reference.
SpatialAcceleration hybridImpedanceAcceleration(const HybridImpedanceParameters& parameters,
                                                const Motion& tool_C, const SpatialForce& h_e_C,
                                                const ToolReference& reference);

}  // namespace coop::control
