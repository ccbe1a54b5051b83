// The peeling environment (design §6, the paper's Eq. 35-36 as we read them).
//
// The surface is the X-Z plane of the constraint frame {C}; material lies where ^C y > 0.
// Depth of cut d_m = max(0, ^C y_t). With the tangential tool velocity v_tan (the {C} x and z
// components of the tool point's velocity), the machining model acting ON THE TOOL is
//   force  -A_f d_m v_tan - A_n d_m |v_tan| e_y,   torque  -A_tau d_m |v_tan| e_y   (Eq. 36),
// e_y the surface normal. h_e, the wrench the tool exerts on the environment (what the
// force/torque sensor reads, design §2), is the negative of that, world components, about the
// tool point.
//
// Beside it the compliant surface (SpringDamperContact) and the interface both implement
// (ContactModel): the wrench on the tool from the tool point's position and velocity, which the
// plants evaluate inside the integration.
#pragma once

#include <algorithm>
#include <cmath>

#include "coop/model/spatial.hpp"

namespace coop::control {

/// The peeling environment's parameters (Eq. 35-36; the scenario's `environment` section).
struct PeelingEnvironmentParameters {
  Pose surface;                     ///< {C} in {W} (Eq. 35)
  double force_coefficient = 0.0;   ///< A_f [N s/m^2]
  double torque_coefficient = 0.0;  ///< A_tau [N s]
  double normal_coefficient = 0.0;  ///< A_n [N s/m^2] (optional normal thrust)
};

/// Throws std::invalid_argument naming the parameter when a coefficient is negative or not
/// finite, or the surface pose is not finite with a unit quaternion.
void validate(const PeelingEnvironmentParameters& parameters);

/// ^C y of the tool point p_Wt (world), clipped at 0: the depth below the surface {C} at p_WC
/// with normal y_WC = R_WC e_y (3 each, world).
inline double depthBelowSurface(const Vec3& y_WC, const Vec3& p_WC, const Vec3& p_Wt) {
  return std::max(0.0, y_WC.dot(p_Wt - p_WC));
}

/// d_m = max(0, ^C y_t) for the tool point p_Wt (world).
double depthOfCut(const PeelingEnvironmentParameters& parameters, const Vec3& p_Wt);

/// A contact model: h_e (6, world, about the tool point; the wrench the tool exerts on the
/// environment) from the tool point's position p_Wt and velocity v_Wt (3 each, world). The
/// closed loop calls it inside the integration (at every derivative evaluation of either plant)
/// and once per control period for the sensor.
class ContactModel {
 public:
  virtual ~ContactModel() = default;
  /// h_e (6, world, about the tool point) for the tool point's position p_Wt [m] and velocity
  /// v_Wt [m/s] (3 each, world).
  virtual SpatialForce toolWrench(const Vec3& p_Wt, const Vec3& v_Wt) const = 0;
};

/// Eq. 36 with the surface's rotation R_WC formed once (the plants call it at every
/// derivative evaluation).
class PeelingEnvironment final : public ContactModel {
 public:
  /// Copies the parameters (not validated here: see validate()).
  explicit PeelingEnvironment(const PeelingEnvironmentParameters& parameters);
  /// h_e (6, world, about the tool point) for the tool point's position p_Wt and velocity
  /// v_Wt (3 each, world): all of the tool's motion that Eq. 36 depends on.
  SpatialForce toolWrench(const Vec3& p_Wt, const Vec3& v_Wt) const override;
  /// The parameters it was built with.
  const PeelingEnvironmentParameters& parameters() const { return parameters_; }

 private:
  PeelingEnvironmentParameters parameters_;
  RigidTransform X_WC_;  ///< the surface {C}
};

// Eq. 36 (design §6)
inline SpatialForce PeelingEnvironment::toolWrench(const Vec3& p_Wt, const Vec3& v) const {
  const PeelingEnvironmentParameters& p = parameters_;
  const Mat3& R_WC = X_WC_.rotation();
  const double d_m = depthBelowSurface(R_WC.col(1), X_WC_.translation(), p_Wt);
  if (d_m == 0.0) return SpatialForce();
  const double vx_C = R_WC.col(0).dot(v), vz_C = R_WC.col(2).dot(v);  // tangential, in {C}
  const double speed = std::sqrt(vx_C * vx_C + vz_C * vz_C);
  // On the tool, in {C}:
  const Vec3 force_on_tool_C(-p.force_coefficient * d_m * vx_C, -p.normal_coefficient * d_m * speed,
                             -p.force_coefficient * d_m * vz_C);
  const double torque_on_tool_C_y = -p.torque_coefficient * d_m * speed;  // about ^C y only
  // h_e = -(wrench on the tool), world components.
  return SpatialForce(-(R_WC * force_on_tool_C), -torque_on_tool_C_y * R_WC.col(1));
}

/// Tangential friction of the compliant surface.
enum class FrictionLaw {
  None,     ///< no tangential force
  Viscous,  ///< -b v_t
  Coulomb   ///< -mu lambda v_t / sqrt(|v_t|^2 + v_s^2) (regularized)
};

/// A compliant, unilateral surface: the X-Z plane of {C}, material at ^C y > 0 (as the
/// peeling environment). Penetration d = ^C y_t, its rate d' = ^C v_y.
struct SpringDamperParameters {
  double stiffness = 0.0;                    ///< k [N/m]
  double damping = 0.0;                      ///< c [N s/m]
  FrictionLaw friction = FrictionLaw::None;  ///< the tangential friction law
  double viscous_friction = 0.0;             ///< b [N s/m] (FrictionLaw::Viscous)
  double friction_coefficient = 0.0;         ///< mu [-] (FrictionLaw::Coulomb)
  double slip_velocity = 1e-3;               ///< v_s [m/s], regularization of FrictionLaw::Coulomb
};

/// Throws std::invalid_argument naming the key (environment.stiffness ...) when a value is
/// negative or not finite, or slip_velocity is not positive.
void validate(const SpringDamperParameters& parameters);

/// The spring-damper contact in {C} (surface pose x_WC): for d > 0 the normal force magnitude
///   lambda = max(0, k d + c d')     (unilateral: the surface only pushes),
/// the tangential force on the tool with v_t the ^C x, z velocity
///   viscous: -b v_t;  Coulomb (regularized): -mu lambda v_t / sqrt(|v_t|^2 + v_s^2);
/// no friction and no force for d <= 0. The force on the tool is -lambda e_y + friction; h_e is
/// its negative, world components, about the tool point (no torque).
class SpringDamperContact final : public ContactModel {
 public:
  /// `surface`: x_WC, the pose of {C} in {W}; the parameters are copied (not validated here:
  /// see validate()).
  SpringDamperContact(const Pose& surface, const SpringDamperParameters& parameters);
  /// The contact law above: h_e (6, world, about the tool point; zero torque) for the tool
  /// point's position p_Wt [m] and velocity v_Wt [m/s] (3 each, world).
  SpatialForce toolWrench(const Vec3& p_Wt, const Vec3& v_Wt) const override;
  /// The parameters it was built with.
  const SpringDamperParameters& parameters() const { return parameters_; }

 private:
  RigidTransform X_WC_;  ///< the surface {C}
  SpringDamperParameters parameters_;
};

/// No environment (free motion): h_e = 0 everywhere.
class NoContact final : public ContactModel {
 public:
  SpatialForce toolWrench(const Vec3&, const Vec3&) const override { return SpatialForce(); }
};

/// Eq. 36: h_e (6, world, about the tool point) for the tool frame's pose and twist (world);
/// PeelingEnvironment(parameters).toolWrench(tool_W.p, tool_twist_W.linear()).
SpatialForce peelingToolWrench(const PeelingEnvironmentParameters& parameters, const Pose& tool_W,
                               const SpatialVelocity& tool_twist_W);

/// ^C p = R_WC^T (p_W - p_WC): a point (world) in {C}'s components (motionInFrame's position).
inline Vec3 pointInFrame(const RigidTransform& X_WC, const Vec3& p_W) {
  return X_WC.inverseTimes(p_W);
}

namespace detail {
/// motionInFrame written into `m_C` (not API): the controller writes its output's tool motion
/// in place, as a copy of a returned Motion stalls on a store just made (docs/performance.md,
/// "Store forwarding"). `m_C` must not be `motion_W`.
inline void motionInFrameInto(const RigidTransform& X_WC, const Motion& motion_W, Motion& m_C) {
  m_C.pose.p = pointInFrame(X_WC, motion_W.pose.p);
  m_C.pose.q = X_WC.quaternion().conjugate() * motion_W.pose.q;
  m_C.twist = unrotateSpatial(X_WC.rotation(), motion_W.twist);                // Eq. 48 inverted
  m_C.acceleration = unrotateSpatial(X_WC.rotation(), motion_W.acceleration);  // Eq. 49 inverted
}
}  // namespace detail

/// Pose, twist and acceleration of a frame, given in {W}, seen from a frame {C} fixed in {W}:
/// ^C x = x_WC^-1 x, twist and acceleration rotated into {C} (Eq. 45 inverted, Eq. 48-49 with
/// R_WC^T). X_WC: {C} in {W} (a Pose converts; a caller that keeps a RigidTransform forms
/// R_WC once). Inline: in every control step (docs/performance.md).
inline Motion motionInFrame(const RigidTransform& X_WC, const Motion& motion_W) {
  Motion m_C;
  detail::motionInFrameInto(X_WC, motion_W, m_C);
  return m_C;
}

}  // namespace coop::control
