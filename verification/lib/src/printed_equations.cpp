// The printed-equation adjudications of design §4 (printed_equations.hpp), moved from the
// reference suite: the computations are the ones test_reference_printed_equations.cpp ran
// before, unchanged; the suite now calls these functions and asserts their numbers.
#include "coop/verification/printed_equations.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "check_util.hpp"
#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"
#include "coop/reference/reference_model.hpp"
#include "random_system.hpp"
#include "reference_systems.hpp"

namespace coop::verification {

bool PrintedEquationAdjudication::passed() const {
  for (const PrintedCriterion& c : criteria)
    if (!c.passed()) return false;
  return !criteria.empty();
}

namespace {

enum class Inertias { Isotropic, AnisotropicObjectOnly, Anisotropic };

/// One random sample: model, state, input, the reference's forward dynamics and the reduced
/// model's terms (computeReducedModel + forwardDynamics + C as printed).
struct Sample {
  const CooperativeModel* model = nullptr;
  ObjectState state;
  CooperativeInput input;
  ReferenceEvaluation reference;
  CooperativeData* data = nullptr;
};

/// Runs `visit` on 8 (N = 1..8) x models_per_n x states_per_model samples.
long forEachSample(unsigned seed, Inertias inertias, int models_per_n, int states_per_model,
                   const std::function<void(Sample&)>& visit) {
  Rng rng(seed);
  long count = 0;
  for (int n = 1; n <= 8; ++n) {
    for (int m = 0; m < models_per_n; ++m) {
      CooperativeModel model = randomPhysicalModel(rng, n, inertias != Inertias::Isotropic);
      if (inertias == Inertias::AnisotropicObjectOnly) {
        std::vector<ArmParameters> arms = model.arms;
        for (ArmParameters& a : arms) a.inertia = uniform(rng, 0.3, 3.0) * Mat3::Identity();
        model = makeCooperativeModel(model.object, arms, model.gravity);
      }
      ReferenceModel reference(model);
      CooperativeData data(model);
      for (int k = 0; k < states_per_model; ++k) {
        Sample s;
        s.model = &model;
        s.state = randomState(rng);
        s.input = randomInput(rng, s.state, n);
        reference.evaluate(s.state, s.input, s.reference);
        forwardDynamics(model, data, s.state, s.input);
        computeCoriolisMatrixAsPrinted(model, data, s.state);
        s.data = &data;
        visit(s);
        ++count;
      }
    }
  }
  return count;
}

/// The right-hand side of Eq. 13 solved for H xdd_o, from the reduced model's terms:
///   h_x^d - h_r + h_o^d - J_e^T h_e + h~_x - h_g - (C + D) xd_o - K (x_o - x_o^d).
Vec6 eq13Rhs(const CooperativeData& d, const Vec6& xd) {
  return d.h_xd - d.h_r + d.h_od - d.tool_wrench_on_com + d.h_x_tilde - d.h_g - (d.C + d.D) * xd -
         d.K * d.pose_error;
}

double relErr(const Vec6& a, const Vec6& truth) {
  return (a - truth).norm() / truth.norm();
}

}  // namespace

PrintedEquationAdjudication adjudicateToolJacobianSign() {
  double printed = 0.0, holding = 0.0, model_term = 0.0;
  const long n = forEachSample(61, Inertias::Anisotropic, 3, 8, [&](Sample& s) {
    const Vec3 p_ot = s.state.pose.q * s.model->object.tool.p;
    const Vec6 xd = s.state.twist;
    const Vec6 rhs_without_tool = eq13Rhs(*s.data, xd) + s.data->tool_wrench_on_com;
    const Vec6 acc_holding = s.data->H.llt().solve(
        rhs_without_tool - toolJacobian(p_ot).transpose() * s.input.tool_wrench);
    const Vec6 acc_printed = s.data->H.llt().solve(
        rhs_without_tool - toolJacobianAsPrinted(p_ot).transpose() * s.input.tool_wrench);
    holding = std::max(holding, relErr(acc_holding, s.reference.acceleration));
    printed = std::max(printed, relErr(acc_printed, s.reference.acceleration));
    model_term = std::max(
        model_term,
        (toolJacobian(p_ot).transpose() * s.input.tool_wrench - s.data->tool_wrench_on_com).norm() /
            s.data->tool_wrench_on_com.norm());
  });
  PrintedEquationResult r;
  r.equation = "Eq. 6";
  r.spot = "sign of p_ot x in the tool Jacobian J_e";
  r.printed_form = "J_e = [I, +p_ot x; 0, I]";
  r.holding_form = "J_e = [I, -p_ot x; 0, I] (as Eq. 9): J_e^T h_e = [f_e; tau_e + p_ot x f_e]";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric =
      "max relative error of the object acceleration of Eq. 13 (with the J_e^T h_e of "
      "each form) against the Simbody reference, random states, N 1..8";
  r.details = {{"model_term_max_rel_error", model_term}};
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq06_tool_jacobian_sign.json";
  a.criteria.push_back(
      {"model J_e^T h_e against the form that holds (max rel)", model_term, 1e-14, true});
  a.criteria.push_back({"form that holds", holding, 1e-9, true});
  a.criteria.push_back({"print is wrong", printed, 1e-3, false});
  return a;
}

PrintedEquationAdjudication adjudicateGraspMatrixShape() {
  double printed = 0.0, holding = 0.0, newton_euler = 0.0;
  long shape_mismatches = 0;
  const long n = forEachSample(12, Inertias::Anisotropic, 2, 4, [&](Sample& s) {
    const int N = s.model->numArms();
    std::vector<Vec3> p_oi(N);
    for (int i = 0; i < N; ++i) p_oi[i] = s.state.pose.q * s.model->arms[i].grasp.p;
    const Mat6X G = graspMatrix(p_oi);
    if (G.rows() != 6 || G.cols() != 6 * N) {
      ++shape_mismatches;
      return;
    }
    // G G^+ = I (what Eq. 23 needs), for G as it holds and for the printed size: the printed
    // blocks padded with zero rows to 6N x 6N. Pseudo-inverses by SVD, not by the formula.
    auto identityError = [](const MatX& M) {
      const MatX Mp = M.completeOrthogonalDecomposition().pseudoInverse();
      return (M * Mp - MatX::Identity(M.rows(), M.rows())).norm();
    };
    MatX G_printed = MatX::Zero(6 * N, 6 * N);
    G_printed.topRows(6) = G;
    holding = std::max(holding, identityError(G));
    printed = std::max(printed, identityError(G_printed));
    // h_o = G h with the weld reactions balances the object (the reference's Newton-Euler).
    VecX h(6 * N);
    for (int i = 0; i < N; ++i) h.segment<6>(6 * i) = s.reference.grasp_wrenches[i];
    const Mat3 R = s.state.pose.q.toRotationMatrix();
    const Mat3 J = R * s.model->object.inertia * R.transpose();
    const Vec3 w = s.state.twist.tail<3>();
    Vec6 lhs;
    lhs.head<3>() = s.model->object.mass * (s.reference.acceleration.head<3>() - s.model->gravity);
    lhs.tail<3>() = J * s.reference.acceleration.tail<3>() + w.cross(J * w);
    const Vec6 h_o = G * h +
                     shiftWrench(s.state.pose.q * s.model->object.tool.p, -s.input.tool_wrench) +
                     s.input.object_disturbance;
    newton_euler = std::max(newton_euler, (lhs - h_o).norm() / lhs.norm());
  });
  PrintedEquationResult r;
  r.equation = "Eq. 12";
  r.spot = "shape of the grasp matrix G";
  r.printed_form = "G in R^{6N x 6N} (read: the printed blocks padded with zero rows)";
  r.holding_form = "G = [G_1 ... G_N] in R^{6 x 6N}";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric = "max ||G G^+ - I||_F (I of G's row count; Eq. 23 needs G G^+ = I), G^+ by SVD";
  r.details = {{"newton_euler_max_rel_residual_with_G_h_from_welds", newton_euler},
               {"shape_mismatches", shape_mismatches}};
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq12_grasp_matrix_shape.json";
  a.criteria.push_back(
      {"G is 6 x 6N (shape mismatches)", static_cast<double>(shape_mismatches), 0.0, true});
  a.criteria.push_back({"form that holds", holding, 1e-12, true});
  a.criteria.push_back({"print is wrong (sqrt(6 (N - 1)) for N >= 2)", printed, 1.0, false});
  a.criteria.push_back({"Newton-Euler residual of G h from the welds", newton_euler, 1e-10, true});
  return a;
}

PrintedEquationAdjudication adjudicateCoriolisProduct() {
  double printed = 0.0, holding = 0.0;
  const long n = forEachSample(15, Inertias::AnisotropicObjectOnly, 3, 8, [&](Sample& s) {
    const Vec6 xd = s.state.twist;
    const Vec6 rhs = eq13Rhs(*s.data, xd);
    const Vec6 acc_holding = s.data->H.llt().solve(rhs);
    const Vec6 acc_printed = s.data->H.llt().solve(rhs + (s.data->C - s.data->C_as_printed) * xd);
    holding = std::max(holding, relErr(acc_holding, s.reference.acceleration));
    printed = std::max(printed, relErr(acc_printed, s.reference.acceleration));
  });
  PrintedEquationResult r;
  r.equation = "Eq. 15";
  r.spot = "C xd (velocity-product wrench) with isotropic J_i";
  r.printed_form =
      "C = [0, sum m_i S_w S_pi^T; 0, C_o22 + sum S_pi m_i S_w S_pi^T], "
      "C_o22 = S_w J_o";
  r.holding_form = "Christoffel-consistent C built with d/dt S(p_oi) (model's `coriolis`)";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric =
      "max relative error of the object acceleration of Eq. 13 against the Simbody "
      "reference (anisotropic J_o, isotropic J_i): the printed C xd holds";
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq15_coriolis_product.json";
  a.criteria.push_back({"form that holds", holding, 1e-9, true});
  a.criteria.push_back({"print holds (isotropic J_i)", printed, 1e-9, true});
  return a;
}

namespace {

/// Hdot by a central finite difference along the object's rotation (H depends on the
/// orientation only): H(q(t +- h)), q(t +- h) = exp(+-h w) q.
Mat6 inertiaMatrixRate(const CooperativeModel& model, const ObjectState& x,
                       const CooperativeInput& input, double h) {
  CooperativeData d(model);
  auto H_at = [&](double dt) {
    ObjectState y = x;
    y.pose.q = integrateQuaternion(x.pose.q, x.twist.tail<3>(), dt);
    computeArmKinematics(model, d, y, input);
    computeInertiaMatrix(model, d);
    return Mat6(d.H);
  };
  return (H_at(h) - H_at(-h)) / (2.0 * h);
}

}  // namespace

std::vector<PrintedEquationAdjudication> adjudicateCoriolisIdentities() {
  double quad_printed = 0.0, quad_holding = 0.0, skew_printed = 0.0, skew_holding = 0.0;
  const double h = 1e-5;
  const long n = forEachSample(1515, Inertias::Anisotropic, 2, 6, [&](Sample& s) {
    const Mat6 Hdot = inertiaMatrixRate(*s.model, s.state, s.input, h);
    const Vec6 xd = s.state.twist;
    for (const bool is_printed : {true, false}) {
      const Mat6& C = is_printed ? s.data->C_as_printed : s.data->C;
      const Mat6 N = Hdot - 2.0 * C;
      const double scale = Hdot.norm() + 2.0 * C.norm();
      const double quad = std::abs(xd.dot(N * xd)) / (xd.squaredNorm() * scale);
      const double skew = (N + N.transpose()).norm() / scale;
      (is_printed ? quad_printed : quad_holding) =
          std::max(is_printed ? quad_printed : quad_holding, quad);
      (is_printed ? skew_printed : skew_holding) =
          std::max(is_printed ? skew_printed : skew_holding, skew);
    }
  });
  PrintedEquationResult q;
  q.equation = "Eq. 15";
  q.spot = "quadratic identity xd^T (Hdot - 2C) xd = 0 (used in Eq. 28-29)";
  q.printed_form = "C of Eq. 15 as printed";
  q.holding_form = "Christoffel-consistent C (model's `coriolis`)";
  q.printed_error = quad_printed;
  q.holding_error = quad_holding;
  q.samples = n;
  q.metric =
      "max |xd^T (Hdot - 2C) xd| / (|xd|^2 (||Hdot||_F + 2 ||C||_F)), Hdot by central "
      "finite differences (h = 1e-5) along the rotation; both forms satisfy it";
  PrintedEquationResult k;
  k.equation = "Eq. 15";
  k.spot = "skew-symmetry of Hdot - 2C";
  k.printed_form = "C of Eq. 15 as printed";
  k.holding_form = "Christoffel-consistent C (model's `coriolis`)";
  k.printed_error = skew_printed;
  k.holding_error = skew_holding;
  k.samples = n;
  k.metric =
      "max ||(Hdot - 2C) + (Hdot - 2C)^T||_F / (||Hdot||_F + 2 ||C||_F), Hdot by "
      "central finite differences (h = 1e-5)";
  const double fd_tol = std::sqrt(std::numeric_limits<double>::epsilon());
  PrintedEquationAdjudication quadratic;
  quadratic.record = q;
  quadratic.file_name = "printed_eq15_quadratic_identity.json";
  quadratic.criteria.push_back({"form that holds", quad_holding, fd_tol, true});
  quadratic.criteria.push_back({"print holds", quad_printed, fd_tol, true});
  PrintedEquationAdjudication skew_symmetry;
  skew_symmetry.record = k;
  skew_symmetry.file_name = "printed_eq15_skew_symmetry.json";
  skew_symmetry.criteria.push_back({"form that holds", skew_holding, fd_tol, true});
  skew_symmetry.criteria.push_back({"print is wrong", skew_printed, 1e-2, false});
  return {quadratic, skew_symmetry};
}

PrintedEquationAdjudication adjudicateStiffnessSplit() {
  double printed = 0.0, holding = 0.0, split = 0.0;
  const long n = forEachSample(1719, Inertias::Anisotropic, 3, 8, [&](Sample& s) {
    const CooperativeData& d = *s.data;
    const Vec6 rhs = eq13Rhs(d, s.state.twist);
    // Literal reading of Eq. 40-44: the orientation part of x_oi - x_oi^d is the EE's own
    // orientation error e(q_i, q_i^d), added to h_r on top of kappa_i e(q_o, q_o^d) in K.
    Vec6 h_r_orientation = Vec6::Zero();
    for (int i = 0; i < s.model->numArms(); ++i) {
      const Quat& q_grasp = s.model->arms[i].grasp.q;
      const Quat q_i = s.state.pose.q * q_grasp;            // Eq. 8
      const Quat q_i_d = s.input.desired.pose.q * q_grasp;  // Eq. 8 on the desired object
      h_r_orientation.tail<3>() += s.model->arms[i].rot_stiffness * orientationError(q_i, q_i_d);
    }
    const Vec6 acc_holding = d.H.llt().solve(rhs);
    const Vec6 acc_printed = d.H.llt().solve(rhs - h_r_orientation);
    holding = std::max(holding, relErr(acc_holding, s.reference.acceleration));
    printed = std::max(printed, relErr(acc_printed, s.reference.acceleration));
    // The split: K (x_o - x_o^d) + h_r = -sum_i G_i K_i (x_i^d - x_i), the arms' springs
    // (which the reference applies: see test_reference_forward_dynamics).
    Vec6 springs = Vec6::Zero();
    for (int i = 0; i < s.model->numArms(); ++i)
      springs += shiftWrench(d.arms[i].p_oi, d.arms[i].spring_wrench);
    split = std::max(split, (d.K * d.pose_error + d.h_r + springs).norm() / springs.norm());
  });
  PrintedEquationResult r;
  r.equation = "Eq. 17/19";
  r.spot = "stiffness split between K (x_o - x_o^d) and h_r; orientation part of h_r";
  r.printed_form =
      "literal Eq. 40-44: h_r = sum [k_i, 0; S_pi k_i, kappa_i] (x_oi - x_oi^d) with "
      "the orientation part of x_oi - x_oi^d read as e(q_i, q_i^d), on top of "
      "sum kappa_i e(q_o, q_o^d) in K (double counting)";
  r.holding_form =
      "K of Eq. 17 carries sum kappa_i e(q_o, q_o^d); h_r has only the positional "
      "part sum [k_i; S_pi k_i] (p_oi - p_oi^d) (e(q_i, q_i^d) = e(q_o, q_o^d) "
      "under the rigid grasp)";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric =
      "max relative error of the object acceleration of Eq. 13 against the Simbody "
      "reference";
  r.details = {{"split_max_rel_residual_K_e_plus_h_r_vs_arm_springs", split}};
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq17_19_stiffness_split.json";
  a.criteria.push_back({"form that holds", holding, 1e-9, true});
  a.criteria.push_back({"print is wrong", printed, 1e-3, false});
  a.criteria.push_back({"K e + h_r against the arm springs (max rel)", split, 1e-12, true});
  return a;
}

PrintedEquationAdjudication adjudicateSqiTerms() {
  double printed = 0.0, holding = 0.0;
  const long n = forEachSample(4044, Inertias::Isotropic, 3, 8, [&](Sample& s) {
    const CooperativeData& d = *s.data;
    const Vec6 xd = s.state.twist;
    const Mat3 S_w = skew(xd.tail<3>());
    // Printed reading: S_qi = S(R_WO ^O eps_i), the vector part of the grasp orientation
    // ^O q_i in world components (as S_pi = S(R_WO ^O p_oi)), entering Eq. 43-44 as H22
    // += J_i S_qi^T, C22 += J_i S_w S_qi^T, D22 += delta_i S_qi^T.
    Mat6 H = d.H, CD = d.C + d.D;
    for (int i = 0; i < s.model->numArms(); ++i) {
      const ArmParameters& arm = s.model->arms[i];
      const Mat3 S_qT = skew(s.state.pose.q * arm.grasp.q.vec()).transpose();
      H.block<3, 3>(3, 3) += d.arms[i].J_W * S_qT;
      CD.block<3, 3>(3, 3) += d.arms[i].J_W * S_w * S_qT + arm.rot_damping * S_qT;
    }
    const Vec6 rhs_printed = eq13Rhs(d, xd) + (d.C + d.D) * xd - CD * xd;
    const Vec6 acc_printed = H.partialPivLu().solve(rhs_printed);
    const Vec6 acc_holding = d.H.llt().solve(eq13Rhs(d, xd));
    holding = std::max(holding, relErr(acc_holding, s.reference.acceleration));
    printed = std::max(printed, relErr(acc_printed, s.reference.acceleration));
  });
  PrintedEquationResult r;
  r.equation = "Eq. 40-44";
  r.spot = "the S_qi terms of Appendix A (absent from Eq. 14-16)";
  r.printed_form =
      "w_i = (I + S_qi^T) w_o with S_qi = S(R_WO ^O eps_i) (our reading: vector "
      "part of the grasp quaternion in world, like S_pi): extra J_i S_qi^T, "
      "J_i S_w S_qi^T, delta_i S_qi^T in the angular rows of Eq. 43-44";
  r.holding_form = "S_qi = 0: w_i = w_o and alpha_i = alpha_o (rigid grasp, Section 3.1)";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric =
      "max relative error of the object acceleration against the Simbody reference, "
      "isotropic J_i, random grasp orientations";
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq40_44_s_qi_terms.json";
  a.criteria.push_back({"form that holds", holding, 1e-9, true});
  a.criteria.push_back({"print is wrong", printed, 1e-3, false});
  return a;
}

PrintedEquationAdjudication adjudicateLoadDistribution() {
  // With the object on its target (x_o = x_o^d, xd_o = xd_o^d), isotropic J_i, no
  // disturbances, h_i^d = G^+ h_o^t with h_o^t from the object's inverse dynamics (Eq.
  // 22), the reference's weld reactions are h^d: the object follows xdd_o^t and (I - G^+
  // G) h = 0.
  double internal = 0.0, identity = 0.0, tracking = 0.0, internal_weighted = 0.0;
  Rng rng(2323);
  long n = 0;
  for (int N = 1; N <= 8; ++N) {
    for (int m = 0; m < 3; ++m) {
      const CooperativeModel model = randomPhysicalModel(rng, N, false);
      ReferenceModel reference(model);
      for (int k = 0; k < 6; ++k) {
        ObjectState x = randomState(rng);
        CooperativeInput in(N);
        in.desired.pose = x.pose;
        in.desired.twist = x.twist;
        in.desired.acceleration = randomVec6(rng, 2.0);
        in.tool_wrench = randomVec6(rng, 20.0);
        const Mat3 R = x.pose.q.toRotationMatrix();
        const Mat3 J = R * model.object.inertia * R.transpose();
        const Vec3 w = x.twist.tail<3>();
        const Vec3 p_ot = x.pose.q * model.object.tool.p;
        Vec6 h_ot;  // Eq. 22: H_o xdd + C_o xd + h_g + J_e^T h_e
        h_ot.head<3>() = model.object.mass * (in.desired.acceleration.head<3>() - model.gravity);
        h_ot.tail<3>() = J * in.desired.acceleration.tail<3>() + w.cross(J * w);
        h_ot += shiftWrench(p_ot, in.tool_wrench);
        std::vector<Vec3> p_oi(N);
        for (int i = 0; i < N; ++i) p_oi[i] = x.pose.q * model.arms[i].grasp.p;
        VecX h_d(6 * N), h_int(6 * N);
        applyGraspPseudoInverse(p_oi, h_ot, h_d);  // Eq. 23
        for (int i = 0; i < N; ++i) in.arm_wrenches[i] = h_d.segment<6>(6 * i);
        const ReferenceEvaluation e = reference.evaluate(x, in);
        VecX h(6 * N);
        for (int i = 0; i < N; ++i) h.segment<6>(6 * i) = e.grasp_wrenches[i];
        applyInternalWrenchProjector(p_oi, h, h_int);
        internal = std::max(internal, h_int.norm() / h.norm());
        tracking = std::max(tracking, relErr(e.acceleration, in.desired.acceleration));
        const Mat6X G = graspMatrix(p_oi);
        identity = std::max(identity, (G * graspPseudoInverse(p_oi) - Mat6::Identity()).norm());
        // For contrast: a weighted pseudo-inverse distributes h_o^t with an internal part
        // in the Moore-Penrose sense (so the verdict depends on using G^+ of Eq. 23).
        std::vector<Mat6> W(N);
        for (int i = 0; i < N; ++i) {
          W[i] = Mat6::Identity();
          W[i].topLeftCorner<3, 3>() = randomSpd(rng, 0.2, 5.0);
          W[i].bottomRightCorner<3, 3>() = randomSpd(rng, 0.2, 5.0);
        }
        VecX h_w(6 * N);
        applyWeightedGraspPseudoInverse(p_oi, W, h_ot, h_w);
        applyInternalWrenchProjector(p_oi, h_w, h_int);
        if (N > 1) internal_weighted = std::max(internal_weighted, h_int.norm() / h_w.norm());
        ++n;
      }
    }
  }
  PrintedEquationResult r;
  r.equation = "Eq. 23";
  r.spot = "load distribution h^d = G^+ h_o^t: G G^+ = I and no internal wrench";
  r.printed_form = "[h_1^d ... h_N^d] = G^+ h_o^t, G^+ = G^T (G G^T)^-1 (Moore-Penrose)";
  r.holding_form = "as printed";
  r.printed_error = internal;
  r.holding_error = internal;
  r.samples = n;
  r.metric =
      "max ||(I - G^+ G) h|| / ||h|| of the reference's weld reactions h with the object "
      "on its target and h^d = G^+ h_o^t (isotropic J_i)";
  r.details = {{"max_GGplus_minus_I_F", identity},
               {"max_rel_tracking_error_of_object_acceleration", tracking},
               {"weighted_pseudo_inverse_internal_fraction_for_contrast", internal_weighted}};
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq23_no_internal_wrench.json";
  a.criteria.push_back({"no internal wrench", internal, 1e-12, true});
  a.criteria.push_back({"G G^+ = I", identity, 1e-12, true});
  a.criteria.push_back({"object follows xdd_o^t", tracking, 1e-10, true});
  a.criteria.push_back(
      {"a weighted pseudo-inverse leaves an internal part", internal_weighted, 1e-3, false});
  return a;
}

PrintedEquationAdjudication adjudicateAnisotropicInertia() {
  double printed = 0.0, holding = 0.0, printed_body = 0.0;
  const long n = forEachSample(1415, Inertias::Anisotropic, 3, 8, [&](Sample& s) {
    const CooperativeData& d = *s.data;
    const Vec6 xd = s.state.twist;
    const Vec6 rhs = eq13Rhs(d, xd);
    const Vec6 acc_holding = d.H.llt().solve(rhs);
    // Reading A: J_i rotating with the EE (world components), C as printed (no w x J_i
    // w).
    const Vec6 acc_printed = d.H.llt().solve(rhs + (d.C - d.C_as_printed) * xd);
    // Reading B: J_o and J_i taken literally as the constant matrices of the parameters.
    Mat6 H_body = d.H;
    Mat3 dJ = s.model->object.inertia - d.J_o_W;
    for (int i = 0; i < s.model->numArms(); ++i) dJ += s.model->arms[i].inertia - d.arms[i].J_W;
    H_body.block<3, 3>(3, 3) += dJ;
    const Mat3 Jo = s.model->object.inertia;
    Mat6 C_body = d.C_as_printed;
    C_body.block<3, 3>(3, 3) += skew(xd.tail<3>()) * (Jo - d.J_o_W);
    const Vec6 acc_body = H_body.llt().solve(rhs + (d.C - C_body) * xd);
    holding = std::max(holding, relErr(acc_holding, s.reference.acceleration));
    printed = std::max(printed, relErr(acc_printed, s.reference.acceleration));
    printed_body = std::max(printed_body, relErr(acc_body, s.reference.acceleration));
  });
  PrintedEquationResult r;
  r.equation = "Eq. 14-15";
  r.spot = "anisotropic J_i: the gyroscopic w x J_i w of the end effectors";
  r.printed_form =
      "H with sum J_i, C as printed (no J_i term); reading A: J_i in world "
      "components (rotating with the EE)";
  r.holding_form =
      "H with J_i^W = R_WXi J_i R_WXi^T and C with the Christoffel term of every "
      "J_i^W (C xd includes sum w x J_i^W w)";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = n;
  r.metric =
      "max relative error of the object acceleration against the Simbody reference, "
      "anisotropic J_o and J_i";
  r.details = {{"printed_reading_B_constant_body_frame_J_max_rel_error", printed_body}};
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq14_15_anisotropic_inertia.json";
  a.criteria.push_back({"form that holds", holding, 1e-9, true});
  a.criteria.push_back({"print is wrong (reading A)", printed, 1e-3, false});
  a.criteria.push_back({"print is wrong (reading B)", printed_body, 1e-3, false});
  return a;
}

namespace {

/// A frame moving with constant linear acceleration and a rotation about a fixed axis
/// with constant angular acceleration; its pose at time t.
struct Trajectory {
  Vec3 p0, v0, a0, axis;
  double theta0, omega, alpha;
  Quat q0;
  Pose at(double t) const {
    Pose x;
    x.p = p0 + v0 * t + 0.5 * a0 * t * t;
    x.q = Quat(Eigen::AngleAxisd(theta0 + omega * t + 0.5 * alpha * t * t, axis)) * q0;
    return x;
  }
  Vec6 twist(double t) const {
    Vec6 V;
    V << v0 + a0 * t, (omega + alpha * t) * axis;
    return V;
  }
  Vec6 acceleration() const {
    Vec6 A;
    A << a0, alpha * axis;
    return A;
  }
};

Trajectory randomTrajectory(Rng& rng) {
  Trajectory T;
  T.p0 = randomVec3(rng, 2.0);
  T.v0 = randomVec3(rng, 1.0);
  T.a0 = randomVec3(rng, 1.0);
  T.axis = randomVec3(rng, 1.0).normalized();
  T.theta0 = uniform(rng, -3.0, 3.0);
  T.omega = uniform(rng, -2.0, 2.0);
  T.alpha = uniform(rng, -2.0, 2.0);
  T.q0 = randomQuat(rng);
  return T;
}

/// 5-point central first derivative.
template <class F>
auto d1(const F& f, double h) -> decltype(f(0.0)) {
  using Value = decltype(f(0.0));
  return Value((f(-2 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2 * h)) / (12.0 * h));
}

}  // namespace

PrintedEquationAdjudication adjudicateCoriolisFactor() {
  double printed = 0.0, holding = 0.0;
  Rng rng(47);
  const int samples = 200;
  const double h = 1e-3;
  for (int k = 0; k < samples; ++k) {
    const Trajectory AB = randomTrajectory(rng), BC = randomTrajectory(rng);
    auto pose_AC = [&](double t) { return composePose(AB.at(t), BC.at(t)); };
    // Truth from the composed pose alone: a = d2p/dt2, w = vec(2 qdot q^*), alpha =
    // dw/dt, all by 5-point central differences.
    auto p = [&](double t) -> Vec3 { return pose_AC(t).p; };
    auto v = [&](double t) -> Vec3 { return d1([&](double s) -> Vec3 { return p(t + s); }, h); };
    auto w = [&](double t) -> Vec3 {
      const Vec4 qdot = d1([&](double s) -> Vec4 { return quatToWxyz(pose_AC(t + s).q); }, h);
      const Quat q = pose_AC(t).q;
      return 2.0 * (quatFromWxyz(qdot) * q.conjugate()).vec();
    };
    Vec6 A_fd;
    A_fd << d1(v, h), d1(w, h);
    // AB's twist and acceleration are in {A} components, BC's in {B} (Appendix B).
    const Vec6 A_holding = composeAcceleration(AB.at(0), AB.twist(0), AB.acceleration(), BC.at(0),
                                               BC.twist(0), BC.acceleration());
    const Vec6 A_printed = composeAccelerationAsPrinted(AB.at(0), AB.twist(0), AB.acceleration(),
                                                        BC.at(0), BC.twist(0), BC.acceleration());
    holding = std::max(holding, relErr(A_holding, A_fd));
    printed = std::max(printed, relErr(A_printed, A_fd));
  }
  PrintedEquationResult r;
  r.equation = "Eq. 47";
  r.spot = "Coriolis term of the acceleration composition (Appendix B)";
  r.printed_form = "[w_b x R, 0; 0, w_b x R] ^B xd_bc (single w_b x ^A v_bc)";
  r.holding_form = "[2 w_b x R, 0; 0, w_b x R] ^B xd_bc (Coriolis 2 w_b x ^A v_bc)";
  r.printed_error = printed;
  r.holding_error = holding;
  r.samples = samples;
  r.metric =
      "max relative error of ^A xdd_ac against 5-point finite differences (h = 1e-3) of "
      "the composed pose (Eq. 45)";
  PrintedEquationAdjudication a;
  a.record = r;
  a.file_name = "printed_eq47_coriolis_factor.json";
  a.criteria.push_back(
      {"form that holds", holding, std::sqrt(std::numeric_limits<double>::epsilon()), true});
  a.criteria.push_back({"print is wrong", printed, 1e-3, false});
  return a;
}

std::vector<PrintedEquationAdjudication> adjudicatePrintedEquations() {
  std::vector<PrintedEquationAdjudication> all = {
      adjudicateToolJacobianSign(), adjudicateGraspMatrixShape(), adjudicateAnisotropicInertia(),
      adjudicateCoriolisProduct()};
  for (PrintedEquationAdjudication& a : adjudicateCoriolisIdentities()) all.push_back(a);
  all.push_back(adjudicateStiffnessSplit());
  all.push_back(adjudicateLoadDistribution());
  all.push_back(adjudicateSqiTerms());
  all.push_back(adjudicateCoriolisFactor());
  return all;
}

CheckResult checkPrintedEquations(const CheckContext&) {
  CheckResult r;
  r.name = "printed_equations";
  r.title = "design §4: the printed equations, each as printed and in the form that holds";
  r.compared =
      "each suspect spot of the print evaluated as printed and in the form that holds "
      "against "
      "the Simbody reference or finite differences (the computations of the reference "
      "suite's "
      "test_reference_printed_equations.cpp, which calls the same functions)";
  r.metric =
      "number of failed verdict criteria (form that holds within tolerance, print wrong "
      "by at least the stated margin where it is wrong, auxiliary facts)";
  r.unit = "failed criteria";
  r.tolerance = 0.0;
  int failed = 0;
  for (const PrintedEquationAdjudication& a : adjudicatePrintedEquations()) {
    r.printed_equations.push_back(a.record);
    r.samples += a.record.samples;
    for (const PrintedCriterion& c : a.criteria) {
      const std::string label = a.record.equation + " (" + a.record.spot + "): " + c.what;
      r.addRow(label, detail::sci(c.value) + (c.at_most ? " <= " : " >= ") + detail::sci(c.limit) +
                          (c.passed() ? ": PASS" : ": FAIL"));
      if (!c.passed()) {
        ++failed;
        r.worst_at += (r.worst_at.empty() ? "" : "; ") + label;
      }
    }
  }
  r.worst_error = failed;
  r.judge();
  return r;
}

}  // namespace coop::verification
