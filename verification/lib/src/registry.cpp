// The checks `coop verify` runs, in report order. A new check: declare it in checks.hpp (or
// its own header), implement it under verification/lib/src and add one line here. With a user
// system in the context, each check runs on that system or reports itself not applicable.
#include "coop/verification/check.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/golden.hpp"
#include "coop/verification/printed_equations.hpp"
#include "systems.hpp"

namespace coop::verification {

namespace {

/// `run` on the built-in systems only; with a user system: not applicable for `reason`.
std::function<CheckResult(const CheckContext&)> builtinOnly(const std::string& name,
                                                            const std::string& title,
                                                            CheckResult (*run)(const CheckContext&),
                                                            const std::string& reason) {
  return [name, title, run, reason](const CheckContext& context) {
    return context.system ? detail::notApplicable(name, title, reason) : run(context);
  };
}

}  // namespace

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
  registry.add(
      {"printed_equations", "design §4: printed equations",
       builtinOnly("printed_equations", "design §4: printed equations", checkPrintedEquations,
                   "the printed-equation adjudications are statements about the "
                   "paper's print, independent of the system (run coop verify without "
                   "a scenario)")});
  registry.add(
      {"closed_loop_plants", "closed loop: reduced vs reference plant", checkClosedLoopPlants});
  registry.add({"paper_claims", "design §7: paper claims (Fig. 7-14)", checkPaperClaims});
  registry.add({"closed_loop_noise", "closed loop with noise: RMS errors (informational)",
                checkClosedLoopNoise});
  registry.add({"golden_regression", "golden regression: reference plant vs fixtures/golden",
                builtinOnly("golden_regression", "golden regression", checkGoldenRegression,
                            "the built-in golden set holds the built-in systems; record and "
                            "check the scenario's own trajectories with coop golden record / "
                            "coop golden check")});
  return registry;
}

}  // namespace coop::verification
