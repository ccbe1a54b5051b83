// The checks `coop verify` runs, in report order. A new check: declare it in checks.hpp (or
// its own header), implement it under verification/lib/src and add one line here.
#include "coop/verification/check.hpp"
#include "coop/verification/checks.hpp"

namespace coop::verification {

CheckRegistry builtinChecks() {
  CheckRegistry registry;
  registry.add(
      {"reduced_vs_newton_euler", "reduced model vs Newton-Euler", checkReducedVsNewtonEuler});
  registry.add(
      {"reduced_vs_reference", "reduced model vs Simbody reference", checkReducedVsReference});
  registry.add({"coriolis_skew_symmetry", "Eq. 15: Hdot - 2C", checkCoriolisSkewSymmetry});
  registry.add({"appendix_b", "Appendix B, Eq. 45-51", checkAppendixB});
  registry.add({"tool_jacobian", "Eq. 6: J_e", checkToolJacobian});
  registry.add({"grasp_matrix", "Eq. 11-12, 23: grasp matrix", checkGraspMatrix});
  registry.add(
      {"energy_conservation", "Section 4.2: energy conservation", checkEnergyConservation});
  registry.add({"passivity", "Section 4.2: Eq. 27-32 passivity", checkPassivity});
  registry.add({"theorem1_regulation", "Theorem 1: regulation", checkTheorem1Regulation});
  return registry;
}

}  // namespace coop::verification
