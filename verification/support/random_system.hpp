// Random cooperative systems, states and inputs for the verification suite. Deterministic for a
// given generator state, so every failure is reproducible from the seed the test prints.
#pragma once

#include <random>

#include "coop/model/cooperative.hpp"

namespace coop::verification {

using Rng = std::mt19937_64;

/// Uniform in [lo, hi).
double uniform(Rng& rng, double lo, double hi);
/// Each component uniform in [-half_width, half_width).
Vec3 randomVec3(Rng& rng, double half_width);
Vec6 randomVec6(Rng& rng, double half_width);
/// Uniformly distributed unit quaternion.
Quat randomQuat(Rng& rng);
/// Random symmetric positive-definite matrix with eigenvalues in [lo, hi] and random axes.
Mat3 randomSpd(Rng& rng, double lo, double hi);

/// Random model with N arms: grasp points within 2 m of the COM, random grasp orientations and
/// tool pose. Isotropic: scalar inertias, damping and stiffness (times I). Anisotropic: full SPD
/// J_o, J_i (body frames) and full SPD damping and stiffness (world frame).
CooperativeModel randomModel(Rng& rng, int num_arms, bool anisotropic);

/// Random object state: position within 3 m, random orientation, velocity up to 2 m/s and
/// angular velocity up to 2 rad/s per component.
ObjectState randomState(Rng& rng);

/// Random inputs for N arms: desired object motion near the state (pose offset up to 0.3 m,
/// rotation up to ~0.5 rad), random desired twist/acceleration, h_i^d, h_e, disturbances.
CooperativeInput randomInput(Rng& rng, const ObjectState& state, int num_arms);

}  // namespace coop::verification
