// The printed-equation adjudications of design §4: for each
// suspect spot of the print, the printed form and the form that holds are evaluated and their
// errors measured against the truth -- the Simbody reference (object accelerations, weld
// reactions) or finite differences (Hdot, Eq. 47). Each function returns the record and the
// criteria of its verdict; `coop verify` (checkPrintedEquations) and the reference suite
// (test_reference_printed_equations.cpp, which also writes the records as JSON) call the same
// functions, so the report and the suite cannot disagree.
#pragma once

#include <string>
#include <vector>

#include "coop/verification/check.hpp"

namespace coop::verification {

/// One condition of a verdict: value <= limit (at_most) or value >= limit.
struct PrintedCriterion {
  std::string what;     ///< what `value` measures
  double value = 0.0;   ///< the measured value
  double limit = 0.0;   ///< its bound
  bool at_most = true;  ///< true: value <= limit passes; false: value >= limit passes
  /// Whether the condition holds (false for NaN).
  bool passed() const { return at_most ? value <= limit : value >= limit; }
};

/// One adjudication: the record (report and JSON) and the criteria of its verdict.
struct PrintedEquationAdjudication {
  PrintedEquationResult record;  ///< the printed and the holding form with their errors
  std::string file_name;         ///< the JSON record's name (printed_*.json)
  /// The verdict: the form that holds holds (error small), the print fails where it is wrong
  /// (error large) or holds where it is right, and the auxiliary facts of `record.details`.
  std::vector<PrintedCriterion> criteria;
  /// True when there are criteria and every one passes.
  bool passed() const;
};

/// Eq. 6: the sign of p_ot x in J_e (object acceleration of Eq. 13 vs the reference).
/// details: model_term_max_rel_error (the model's J_e^T h_e against the form that holds).
PrintedEquationAdjudication adjudicateToolJacobianSign();
/// Eq. 12: G is 6 x 6N (||G G^+ - I||, and h_o = G h from the weld reactions balances the
/// object). details: newton_euler_..., shape_mismatches.
PrintedEquationAdjudication adjudicateGraspMatrixShape();
/// Eq. 15: C xd as printed with isotropic J_i (holds).
PrintedEquationAdjudication adjudicateCoriolisProduct();
/// Eq. 15: the quadratic identity (both forms hold) and the skew-symmetry of Hdot - 2C (the
/// printed C fails), Hdot by central differences: two records.
std::vector<PrintedEquationAdjudication> adjudicateCoriolisIdentities();
/// Eq. 17/19: the stiffness split and the orientation part of h_r. details: split_...
PrintedEquationAdjudication adjudicateStiffnessSplit();
/// Eq. 40-44: the S_qi terms of Appendix A.
PrintedEquationAdjudication adjudicateSqiTerms();
/// Eq. 23: the distributed wrenches carry no internal wrench. details: max_GGplus_minus_I_F,
/// max_rel_tracking_error_of_object_acceleration, weighted_pseudo_inverse_..._for_contrast.
PrintedEquationAdjudication adjudicateLoadDistribution();
/// Eq. 14-15 with anisotropic J_i: the missing w x J_i w. details: printed_reading_B_...
PrintedEquationAdjudication adjudicateAnisotropicInertia();
/// Eq. 47: the Coriolis factor of the acceleration composition (finite differences).
PrintedEquationAdjudication adjudicateCoriolisFactor();

/// Every adjudication above, in equation order.
std::vector<PrintedEquationAdjudication> adjudicatePrintedEquations();

/// `coop verify`'s printed_equations check: runs every adjudication (the same sample sizes in
/// quick and full: they take well under a second), puts the records in the report's table and
/// fails when a criterion fails; worst error = the number of failed criteria.
CheckResult checkPrintedEquations(const CheckContext& context);

}  // namespace coop::verification
