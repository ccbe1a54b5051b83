// The printed equations (design §4): for each suspect spot, the printed form and the form that
// holds are evaluated and their errors measured against the truth -- the Simbody reference
// (object accelerations, weld reactions) or finite differences (Hdot, Eq. 47). The computations
// live in verification/lib (printed_equations.hpp), which `coop verify` runs too; this suite
// calls the same functions, writes each record to $COOP_RESULTS_DIR/printed_*.json and asserts
// the verdict, so it fails if the model's form stopped holding or if the print turned out right.
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <limits>

#include "coop/verification/printed_equations.hpp"
#include "coop/verification/reference_results.hpp"

using namespace coop::verification;

namespace {

void report(const PrintedEquationAdjudication& a) {
  const PrintedEquationResult& r = a.record;
  std::cout << "[" << r.equation << ": " << r.spot << "] printed " << r.printed_error
            << ", holding " << r.holding_error << " (" << r.samples << " samples)\n";
  writeResult(a.file_name, r.toJson());
}

double detail(const PrintedEquationAdjudication& a, const char* key) {
  REQUIRE(a.record.details.contains(key));
  return a.record.details.at(key).get<double>();
}

}  // namespace

TEST_CASE("Eq. 6: the sign of p_ot x in J_e", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateToolJacobianSign();
  report(a);
  CHECK(a.record.samples == 8 * 3 * 8);
  CHECK(detail(a, "model_term_max_rel_error") <= 1e-14);  // the model's J_e^T h_e holds
  CHECK(a.record.holding_error <= 1e-9);
  CHECK(a.record.printed_error >= 1e-3);
  CHECK(a.passed());
}

TEST_CASE("Eq. 12: G is 6 x 6N", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateGraspMatrixShape();
  report(a);
  REQUIRE(detail(a, "shape_mismatches") == 0.0);  // G has 6 rows and 6N columns
  CHECK(a.record.holding_error <= 1e-12);
  CHECK(a.record.printed_error >= 1.0);  // sqrt(6 (N - 1)) for N >= 2
  CHECK(detail(a, "newton_euler_max_rel_residual_with_G_h_from_welds") <= 1e-10);
  CHECK(a.passed());
}

TEST_CASE("Eq. 15: C xd as printed (isotropic J_i)", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateCoriolisProduct();
  report(a);
  CHECK(a.record.holding_error <= 1e-9);
  CHECK(a.record.printed_error <= 1e-9);
  CHECK(a.passed());
}

TEST_CASE("Eq. 15: the quadratic identity and the skew-symmetry of Hdot - 2C",
          "[reference][printed]") {
  const std::vector<PrintedEquationAdjudication> both = adjudicateCoriolisIdentities();
  REQUIRE(both.size() == 2);
  const PrintedEquationAdjudication &quadratic = both[0], &skew_symmetry = both[1];
  report(quadratic);
  report(skew_symmetry);
  const double fd_tol = std::sqrt(std::numeric_limits<double>::epsilon());
  CHECK(quadratic.record.holding_error <= fd_tol);
  CHECK(quadratic.record.printed_error <= fd_tol);
  CHECK(skew_symmetry.record.holding_error <= fd_tol);
  CHECK(skew_symmetry.record.printed_error >= 1e-2);
  CHECK(quadratic.passed());
  CHECK(skew_symmetry.passed());
}

TEST_CASE("Eq. 17/19: the stiffness split and the orientation part of h_r",
          "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateStiffnessSplit();
  report(a);
  CHECK(a.record.holding_error <= 1e-9);
  CHECK(a.record.printed_error >= 1e-3);
  CHECK(detail(a, "split_max_rel_residual_K_e_plus_h_r_vs_arm_springs") <= 1e-12);
  CHECK(a.passed());
}

TEST_CASE("Appendix A Eq. 40-44: the S_qi terms", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateSqiTerms();
  report(a);
  CHECK(a.record.holding_error <= 1e-9);
  CHECK(a.record.printed_error >= 1e-3);
  CHECK(a.passed());
}

TEST_CASE("Eq. 23: the distributed wrenches carry no internal wrench", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateLoadDistribution();
  report(a);
  CHECK(a.record.printed_error <= 1e-12);  // the internal fraction (printed = holding form)
  CHECK(a.record.holding_error <= 1e-12);
  CHECK(detail(a, "max_GGplus_minus_I_F") <= 1e-12);
  CHECK(detail(a, "max_rel_tracking_error_of_object_acceleration") <= 1e-10);
  CHECK(detail(a, "weighted_pseudo_inverse_internal_fraction_for_contrast") >= 1e-3);
  CHECK(a.passed());
}

TEST_CASE("Eq. 14-15 with anisotropic J_i: the missing w x J_i w", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateAnisotropicInertia();
  report(a);
  CHECK(a.record.holding_error <= 1e-9);
  CHECK(a.record.printed_error >= 1e-3);
  CHECK(detail(a, "printed_reading_B_constant_body_frame_J_max_rel_error") >= 1e-3);
  CHECK(a.passed());
}

TEST_CASE("Eq. 47: the Coriolis factor of the acceleration composition", "[reference][printed]") {
  const PrintedEquationAdjudication a = adjudicateCoriolisFactor();
  report(a);
  CHECK(a.record.samples == 200);
  CHECK(a.record.holding_error <= std::sqrt(std::numeric_limits<double>::epsilon()));
  CHECK(a.record.printed_error >= 1e-3);
  CHECK(a.passed());
}

TEST_CASE("Printed equations: coop verify's check reports the same records",
          "[reference][printed]") {
  const CheckResult r = checkPrintedEquations(CheckContext{});
  CHECK(r.passed);
  CHECK(r.worst_error == 0.0);
  const std::vector<PrintedEquationAdjudication> all = adjudicatePrintedEquations();
  REQUIRE(r.printed_equations.size() == all.size());
  REQUIRE(all.size() == 10);
  for (std::size_t i = 0; i < all.size(); ++i) {
    CHECK(r.printed_equations[i].equation == all[i].record.equation);
    CHECK(r.printed_equations[i].printed_error == all[i].record.printed_error);
    CHECK(r.printed_equations[i].holding_error == all[i].record.holding_error);
  }
}
