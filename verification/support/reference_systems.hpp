// Systems for the reference suites: random systems the Simbody reference can represent, and the
// paper's three-arm case.
//
// Random systems the Simbody reference can represent. Simbody (like physics) accepts only
// inertias of rigid bodies: principal moments that satisfy the triangle inequality, i.e.
// J = tr(S) I - S for a positive semi-definite second-moment matrix S. random_system.hpp's
// anisotropic inertias are SPD but not always physical, so the reference suites replace them.
#pragma once

#include <string>
#include <vector>

#include "random_system.hpp"

namespace coop::verification {

/// Random physical inertia: J = R diag(b + c, a + c, a + b) R^T with a, b, c uniform in
/// [lo/2, hi/2] (so the principal moments lie in [lo, hi]) and a uniformly random rotation R.
inline Mat3 randomPhysicalInertia(Rng& rng, double lo, double hi) {
  const double a = uniform(rng, 0.5 * lo, 0.5 * hi);
  const double b = uniform(rng, 0.5 * lo, 0.5 * hi);
  const double c = uniform(rng, 0.5 * lo, 0.5 * hi);
  const Mat3 R = randomQuat(rng).toRotationMatrix();
  const Mat3 J = R * Vec3(b + c, a + c, a + b).asDiagonal() * R.transpose();
  return 0.5 * (J + J.transpose());
}

/// randomModel with, when anisotropic, the object's and the arms' inertias replaced by
/// physical ones (ranges as in randomModel: J_o in [0.5, 10], J_i in [0.3, 3]).
inline CooperativeModel randomPhysicalModel(Rng& rng, int num_arms, bool anisotropic) {
  CooperativeModel model = randomModel(rng, num_arms, anisotropic);
  if (!anisotropic) return model;
  ObjectParameters object = model.object;
  object.inertia = randomPhysicalInertia(rng, 0.5, 10.0);
  std::vector<ArmParameters> arms = model.arms;
  for (ArmParameters& arm : arms) arm.inertia = randomPhysicalInertia(rng, 0.3, 3.0);
  return makeCooperativeModel(object, arms, model.gravity);
}

/// The paper's case (Section 5, Eq. 33-34; fixtures/paper_peeling.yaml, which the reference
/// suites cannot read without the I/O layer above them): m_o = 10, J_o = 8 I, tool at
/// (-2, 4, 2); three arms m_i = 1.2, J_i = 1.3 I, d_i = 12, k_i = 2.3, delta_i = 10,
/// kappa_i = 5.
inline CooperativeModel paperModel() {
  ObjectParameters object;
  object.mass = 10.0;
  object.inertia = 8.0 * Mat3::Identity();
  object.tool.p = Vec3(-2.0, 4.0, 2.0);
  const Vec3 grasp_p[3] = {Vec3(1, -1, 1), Vec3(1, 2, 1), Vec3(-2, -1, 1)};
  const Vec3 grasp_rpy_deg[3] = {Vec3(30, -30, 20), Vec3(0, 0, 40), Vec3(-30, 30, -20)};
  std::vector<ArmParameters> arms(3);
  for (int i = 0; i < 3; ++i) {
    ArmParameters& a = arms[i];
    a.name = "arm" + std::to_string(i + 1);
    a.grasp.p = grasp_p[i];
    a.grasp.q = quatFromRpyDeg(grasp_rpy_deg[i]);
    a.mass = 1.2;
    a.inertia = 1.3 * Mat3::Identity();
    a.damping = 12.0 * Mat3::Identity();
    a.stiffness = 2.3 * Mat3::Identity();
    a.rot_damping = 10.0 * Mat3::Identity();
    a.rot_stiffness = 5.0 * Mat3::Identity();
  }
  return makeCooperativeModel(object, arms);
}

/// The paper's start: tool on the surface at (0, 2, 0) with identity orientation, i.e. the
/// object COM at (2, -2, -2), at rest.
inline ObjectState paperStartState() {
  ObjectState x;
  x.pose.p = Vec3(2.0, -2.0, -2.0);
  return x;
}

}  // namespace coop::verification
