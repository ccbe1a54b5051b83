// The checks of `coop verify` that need neither the controller nor the simulation layer:
// the reduced model against the independent Newton-Euler solver and the Simbody reference,
// the Coriolis matrix (Eq. 15), Appendix B (Eq. 45-51), the tool Jacobian (Eq. 6), the grasp
// matrix (Eq. 11-12, 23) and the passivity/energy statements of Section 4.2 (Eq. 27-32,
// Theorem 1). Each returns a judged CheckResult; builtinChecks() registers them all.
#pragma once

#include <string>

#include "coop/sim/simulation.hpp"
#include "coop/verification/check.hpp"

namespace coop::verification {

/// Eq. 13 and Eq. 38 against the Newton-Euler KKT solve of the object and N welded EE bodies
/// (verification/support/newton_euler.hpp) at random states, N = 1..8, isotropic and
/// anisotropic: worst relative error of the object acceleration and the grasp wrenches.
CheckResult checkReducedVsNewtonEuler(const CheckContext& context);

/// Eq. 13 and Eq. 38 against the Simbody closed-chain reference (ReferenceModel) at random
/// states, N = 1..8, isotropic and anisotropic (physical inertias).
CheckResult checkReducedVsReference(const CheckContext& context);

/// Eq. 15: Hdot - 2C skew-symmetric for the Christoffel-consistent C (Hdot by central
/// differences along the motion), xd^T (Hdot - 2C) xd = 0 for the printed C, and the printed
/// C's skew failure (printed-equation row).
CheckResult checkCoriolisSkewSymmetry(const CheckContext& context);

/// Appendix B, Eq. 45-51, against finite differences of composed smooth motions; Eq. 47 as
/// printed beside the form that holds (printed-equation row).
CheckResult checkAppendixB(const CheckContext& context);

/// Eq. 6: J_e with -p_ot x (holds) and +p_ot x (print) in Eq. 13, against the Newton-Euler
/// solve with a tool wrench (printed-equation row).
CheckResult checkToolJacobian(const CheckContext& context);

/// Eq. 11-12 and 23: G is 6 x 6N, G G^+ = I, G^+ equals the SVD pseudo-inverse, the internal
/// projector annihilates G^+ h and is idempotent.
CheckResult checkGraspMatrix(const CheckContext& context);

/// Section 4.2 (a): D_i = 0, no external input, isotropic springs: the total energy
/// (kinetic + spring potential + gravity) along reference trajectories (and reduced-model
/// trajectories) is conserved to 1e-8 relative.
CheckResult checkEnergyConservation(const CheckContext& context);

/// Section 4.2 (b), Eq. 27-32: along damped trajectories with a passive environment, the
/// storage V of Eq. 27 against dV/dt <= y^T u - y^T D y, and the true energy E against
/// dE/dt = y^T u - y^T D y - y^T J_e^T h_e (which implies the inequality).
CheckResult checkPassivity(const CheckContext& context);

/// Section 4.2.2, Theorem 1: regulation to a constant x_o^d without uncertainty (gravity
/// compensated by h_o^t = h_g): the pose error decays; fitted exponential rate, final error.
CheckResult checkTheorem1Regulation(const CheckContext& context);

// ---------------------------------------------------------------------------------------
// The closed loop (design §5-7) on the paper's scenario (checks_closed_loop.cpp)

/// fixtures/paper_peeling.yaml of the source tree this library was built from.
std::string paperScenarioPath();

/// The closed loop of Fig. 4 on the reduced and on the reference plant, noise off (quick: 4 s,
/// full: 30 s): worst tool-position difference against 1e-6 m and worst h_e difference against
/// 1e-4 N, each as a fraction of its tolerance; plant-difference traces as figures.
CheckResult checkClosedLoopPlants(const CheckContext& context);

/// The claims of design §7 (Fig. 7-14) on the reduced plant, noise off (quick: 50 s, the
/// first raster row and Z step; full: the scenario's 200 s), judged by sim::acceptanceChecks
/// (the summary of `coop simulate`); the paper's Fig. 7-14 as figures.
CheckResult checkPaperClaims(const CheckContext& context);

/// The same judgement on any closed-loop scenario over `duration` seconds (the suite uses it to
/// show that a wrong controller fails the claims).
CheckResult checkPaperClaimsOn(const sim::ClosedLoopScenario& scenario, double duration,
                               bool quick);

/// Informational: the closed loop on the reduced plant with noise on (the scenario's noise
/// seed): RMS Y, force and orientation errors and the raster's extents; Fig. 7-14 with noise.
CheckResult checkClosedLoopNoise(const CheckContext& context);

}  // namespace coop::verification
