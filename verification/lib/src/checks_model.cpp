// Checks of the reduced model and its building blocks: Eq. 13/38 against the Newton-Euler
// solver and the Simbody reference, Eq. 15 (Hdot - 2C), Appendix B (Eq. 45-51), Eq. 6 and
// the grasp matrix (Eq. 11-12, 23).
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "check_util.hpp"
#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"
#include "coop/reference/reference_model.hpp"
#include "coop/verification/checks.hpp"
#include "coop/verification/user_system.hpp"
#include "finite_differences.hpp"
#include "newton_euler.hpp"
#include "random_system.hpp"
#include "reference_systems.hpp"
#include "systems.hpp"

namespace coop::verification {

using detail::caseName;
using detail::relativeError;
using detail::sci;
using detail::stack;
using detail::Worst;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

}  // namespace

// ---------------------------------------------------------------------------------------
// Eq. 13 / Eq. 38 vs Newton-Euler

CheckResult checkReducedVsNewtonEuler(const CheckContext& context) {
  CheckResult r;
  r.name = "reduced_vs_newton_euler";
  r.title =
      "Reduced model (Eq. 13, grasp wrenches Eq. 38) against an independent Newton-Euler "
      "solve of the object and N welded EE bodies at random states";
  r.compared =
      "forwardDynamics (Eq. 13-21, 38) vs the dense KKT solve of "
      "verification/support/newton_euler.hpp (shares no code with the model)";
  r.metric =
      "relative error ||x - x_NE|| / ||x_NE|| of the object acceleration and of the "
      "stacked grasp wrenches (worst of both)";
  r.unit = "relative error";
  r.tolerance = 1e-10;
  Rng rng(context.seedFor(r.name));
  const int per_case = context.quick ? 8 : 64;
  Worst acc, wrench, residual, printed_c_iso, printed_c_aniso;
  std::vector<double> acc_errors, wrench_errors;
  for (const detail::SystemFamily& family : detail::systemFamilies(context, false)) {
    {
      const bool anisotropic = family.anisotropic;
      for (int k = 0; k < per_case * family.weight; ++k) {
        const detail::ModelPair models = family.models(rng);
        const CooperativeModel& model = models.tested;
        const int n = model.numArms();
        const ObjectState state = family.state(rng);
        const CooperativeInput input = family.input(rng, state);
        CooperativeData data(model);
        forwardDynamics(model, data, state, input);
        const NewtonEulerSolution ne =
            solveNewtonEuler(models.truth, weldedPlantState(models.truth, state), input);
        const std::string at = family.label + " state " + std::to_string(k);
        std::vector<Vec6> h(n);
        for (int i = 0; i < n; ++i) h[i] = data.arms[i].grasp_wrench;
        const double e_acc = relativeError(data.acceleration, ne.object_acceleration);
        const double e_wrench = relativeError(stack(h), stack(ne.grasp_wrenches));
        acc.update(e_acc, at);
        wrench.update(e_wrench, at);
        residual.update(ne.relative_residual, at);
        acc_errors.push_back(e_acc);
        wrench_errors.push_back(e_wrench);
        // Eq. 14-15 as printed leave out w x J_i w: Eq. 13 re-solved with the printed C.
        computeCoriolisMatrixAsPrinted(model, data, state);
        const Vec6 rhs = data.h_xd - data.h_r + data.h_od - data.tool_wrench_on_com +
                         data.h_x_tilde - data.h_g - data.D * state.twist -
                         data.K * data.pose_error;
        const Vec6 acc_printed = data.llt.solve(rhs - data.C_as_printed * state.twist);
        (anisotropic ? printed_c_aniso : printed_c_iso)
            .update(relativeError(acc_printed, ne.object_acceleration), at);
        ++r.samples;
      }
    }
  }
  r.worst_error = std::max(acc.value, wrench.value);
  r.worst_at =
      acc.value >= wrench.value ? "acceleration, " + acc.where : "grasp wrenches, " + wrench.where;
  r.addRow("worst relative error, object acceleration", sci(acc.value) + " (" + acc.where + ")");
  r.addRow("worst relative error, grasp wrenches", sci(wrench.value) + " (" + wrench.where + ")");
  r.addRow("worst relative KKT residual of the Newton-Euler solve", sci(residual.value));
  r.addRow("states",
           std::to_string(r.samples) + (context.system ? " around the scenario's system"
                                                       : " (N = 1..8, isotropic and anisotropic, " +
                                                             std::to_string(per_case) + " each)"));
  r.addRow("with Eq. 15's printed C: worst acceleration error, isotropic J_i",
           sci(printed_c_iso.value));
  r.addRow("with Eq. 15's printed C: worst acceleration error, anisotropic J_i",
           sci(printed_c_aniso.value) + " (" + printed_c_aniso.where + ")");
  r.figures.push_back(histogramFigure(
      "errors", "Reduced model vs Newton-Euler: error distribution", "log10(relative error)",
      {{"object acceleration", acc_errors}, {"grasp wrenches", wrench_errors}}, true));
  PrintedEquationResult p;
  p.equation = "Eq. 15";
  p.spot = "C xd with anisotropic J_i: Eq. 14-15 leave out the EE gyroscopic torques w x J_i w";
  p.printed_form = "C of Eq. 15 (C_o22 = S(w) J_o, no J_i term)";
  p.holding_form = "C with (1/2)(S(w)J - J S(w) - S(J w)) for the object and every EE body";
  p.printed_error = printed_c_aniso.value;
  p.holding_error = acc.value;
  p.samples = r.samples / 2;
  p.metric =
      "max relative error of the object acceleration vs the Newton-Euler solve, "
      "anisotropic J_i";
  r.printed_equations.push_back(p);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// Eq. 13 / Eq. 38 vs the Simbody reference

CheckResult checkReducedVsReference(const CheckContext& context) {
  CheckResult r;
  r.name = "reduced_vs_reference";
  r.title =
      "Reduced model (Eq. 13, 38) against the Simbody closed-chain reference at random "
      "states";
  r.compared =
      "forwardDynamics vs coop::ReferenceModel::evaluate (Simbody, exact welds): object "
      "acceleration and weld reactions h_i";
  r.metric =
      "relative error of the object acceleration and of the stacked grasp wrenches "
      "(worst of both)";
  r.unit = "relative error";
  r.tolerance = 1e-8;
  Rng rng(context.seedFor(r.name));
  const int models = context.quick ? 1 : 5;
  const int states = context.quick ? 4 : 10;
  Worst acc, wrench, constraint;
  std::vector<double> acc_errors, wrench_errors;
  for (const detail::SystemFamily& family : detail::systemFamilies(context, true)) {
    {
      for (int m = 0; m < models; ++m) {
        const detail::ModelPair pair = family.models(rng);
        const CooperativeModel& model = pair.tested;
        const int n = model.numArms();
        ReferenceModel reference(pair.truth);
        CooperativeData data(model);
        ReferenceEvaluation ref;
        for (int k = 0; k < states * family.weight; ++k) {
          const ObjectState state = family.state(rng);
          const CooperativeInput input = family.input(rng, state);
          reference.evaluate(state, input, ref);
          forwardDynamics(model, data, state, input);
          const std::string at =
              family.label + " model " + std::to_string(m) + " state " + std::to_string(k);
          std::vector<Vec6> h(n);
          for (int i = 0; i < n; ++i) h[i] = data.arms[i].grasp_wrench;
          const double e_acc = relativeError(data.acceleration, ref.acceleration);
          const double e_wrench = relativeError(stack(h), stack(ref.grasp_wrenches));
          acc.update(e_acc, at);
          wrench.update(e_wrench, at);
          constraint.update(ref.constraint_error, at);
          acc_errors.push_back(e_acc);
          wrench_errors.push_back(e_wrench);
          ++r.samples;
        }
      }
    }
  }
  r.worst_error = std::max(acc.value, wrench.value);
  r.worst_at =
      acc.value >= wrench.value ? "acceleration, " + acc.where : "grasp wrenches, " + wrench.where;
  r.addRow("worst relative error, object acceleration", sci(acc.value) + " (" + acc.where + ")");
  r.addRow("worst relative error, grasp wrenches", sci(wrench.value) + " (" + wrench.where + ")");
  r.addRow("worst weld constraint error of the placed states", sci(constraint.value));
  r.figures.push_back(histogramFigure(
      "errors", "Reduced model vs Simbody reference: error distribution", "log10(relative error)",
      {{"object acceleration", acc_errors}, {"grasp wrenches", wrench_errors}}, true));
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// Eq. 15: Hdot - 2C

CheckResult checkCoriolisSkewSymmetry(const CheckContext& context) {
  CheckResult r;
  r.name = "coriolis_skew_symmetry";
  r.title =
      "Eq. 15: Hdot - 2C is skew-symmetric for the Christoffel-consistent C; the printed C "
      "satisfies only the quadratic identity xd^T (Hdot - 2C) xd = 0";
  r.compared =
      "computeCoriolisMatrix and computeCoriolisMatrixAsPrinted vs Hdot from a "
      "fourth-order central difference of H (Eq. 14) along the motion (h = 1e-3 s)";
  r.metric =
      "worst of ||sym(Hdot - 2C)|| / ||Hdot|| (Christoffel C), ||Hdot - C - C^T|| / "
      "||Hdot|| and |xd^T (Hdot - 2C_printed) xd| / (||Hdot|| |xd|^2)";
  r.unit = "relative error";
  r.tolerance = 1e-8;
  Rng rng(context.seedFor(r.name));
  const int per_case = context.quick ? 3 : 15;
  Worst skew_exact, christoffel, quadratic_printed, quadratic_exact;
  double printed_min = std::numeric_limits<double>::infinity();
  Worst printed_skew;
  std::vector<double> exact_values, printed_values;
  for (const detail::SystemFamily& family : detail::systemFamilies(context, false)) {
    {
      for (int k = 0; k < per_case * family.weight; ++k) {
        const CooperativeModel model = family.models(rng).tested;
        const ObjectState state = family.state(rng);
        const CooperativeInput input = family.input(rng, state);
        CooperativeData data(model);
        computeReducedModel(model, data, state, input);
        computeCoriolisMatrixAsPrinted(model, data, state);
        const std::string at = family.label + " state " + std::to_string(k);
        const Mat6 Hdot = inertiaRate(model, state, input, 1e-3);
        const double scale = Hdot.norm();
        const Mat6 X = Hdot - 2.0 * data.C;
        const double e_skew = 0.5 * (X + X.transpose()).norm() / scale;
        skew_exact.update(e_skew, at);
        christoffel.update((Hdot - data.C - data.C.transpose()).norm() / scale, at);
        const double xx = state.twist.squaredNorm() * scale;
        quadratic_exact.update(std::abs(state.twist.dot(X * state.twist)) / xx, at);
        const Mat6 Xp = Hdot - 2.0 * data.C_as_printed;
        quadratic_printed.update(std::abs(state.twist.dot(Xp * state.twist)) / xx, at);
        const double e_printed = 0.5 * (Xp + Xp.transpose()).norm() / scale;
        printed_skew.update(e_printed, at);
        printed_min = std::min(printed_min, e_printed);
        exact_values.push_back(e_skew);
        printed_values.push_back(e_printed);
        ++r.samples;
      }
    }
  }
  r.worst_error = std::max({skew_exact.value, christoffel.value, quadratic_printed.value});
  r.worst_at = skew_exact.where;
  r.addRow("Christoffel C: worst ||sym(Hdot - 2C)|| / ||Hdot||", sci(skew_exact.value));
  r.addRow("Christoffel C: worst ||Hdot - C - C^T|| / ||Hdot||", sci(christoffel.value));
  r.addRow("Christoffel C: worst |xd^T (Hdot - 2C) xd| / (||Hdot|| |xd|^2)",
           sci(quadratic_exact.value));
  r.addRow("printed C: worst |xd^T (Hdot - 2C) xd| / (||Hdot|| |xd|^2)",
           sci(quadratic_printed.value));
  r.addRow("printed C: ||sym(Hdot - 2C)|| / ||Hdot|| (not skew)",
           "between " + sci(printed_min) + " and " + sci(printed_skew.value));
  r.figures.push_back(histogramFigure(
      "skew", "Symmetric part of Hdot - 2C relative to ||Hdot||",
      "log10(||sym(Hdot - 2C)|| / ||Hdot||)",
      {{"Christoffel-consistent C", exact_values}, {"C as printed (Eq. 15)", printed_values}},
      true));
  PrintedEquationResult p;
  p.equation = "Eq. 15";
  p.spot = "is Hdot - 2C skew-symmetric?";
  p.printed_form = "C of Eq. 15: [0, sum m_i S_w S_pi^T; 0, C_o22 + sum S_pi m_i S_w S_pi^T]";
  p.holding_form =
      "Christoffel C: sum A_i^T M_i Adot_i with d/dt S(p_oi) = S(w x p_oi), plus "
      "(1/2)(S(w)J - J S(w) - S(J w)) per body";
  p.printed_error = printed_skew.value;
  p.holding_error = skew_exact.value;
  p.samples = r.samples;
  p.metric =
      "max ||sym(Hdot - 2C)|| / ||Hdot||, Hdot by central differences (both forms "
      "satisfy xd^T (Hdot - 2C) xd = 0 to " +
      sci(std::max(quadratic_printed.value, quadratic_exact.value)) + ")";
  r.printed_equations.push_back(p);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// Appendix B

namespace {

/// A smooth frame motion: p(t) = p0 + a sin(W t + phi), q(t) = exp(r(t)) q0 with the rotation
/// vector r(t) = r0 + b sin(W' t + phi') (component-wise), so the angular velocity changes
/// direction.
struct SmoothFrameMotion {
  Vec3 p0, a, omega_p, phase_p;
  Quat q0;
  Vec3 r0, b, omega_r, phase_r;

  static SmoothFrameMotion random(Rng& rng, bool moving = true) {
    SmoothFrameMotion m;
    m.p0 = randomVec3(rng, 2.0);
    m.a = moving ? randomVec3(rng, 1.0) : Vec3::Zero();
    m.omega_p = Vec3(uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0));
    m.phase_p = randomVec3(rng, 3.0);
    m.q0 = randomQuat(rng);
    m.r0 = randomVec3(rng, 0.5);
    m.b = moving ? randomVec3(rng, 0.8) : Vec3::Zero();
    m.omega_r = Vec3(uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0), uniform(rng, 0.5, 2.0));
    m.phase_r = randomVec3(rng, 3.0);
    return m;
  }

  /// A constant frame (a rigid grasp or tool offset).
  static SmoothFrameMotion fixed(const Pose& offset) {
    SmoothFrameMotion m;
    m.p0 = offset.p;
    m.a = m.phase_p = m.r0 = m.b = m.phase_r = Vec3::Zero();
    m.omega_p = m.omega_r = Vec3::Ones();
    m.q0 = offset.q;
    return m;
  }

  Pose pose(double t) const {
    Pose x;
    Vec3 r;
    for (int k = 0; k < 3; ++k) {
      x.p[k] = p0[k] + a[k] * std::sin(omega_p[k] * t + phase_p[k]);
      r[k] = r0[k] + b[k] * std::sin(omega_r[k] * t + phase_r[k]);
    }
    const double angle = r.norm();
    x.q = (angle > 0 ? Quat(Eigen::AngleAxisd(angle, r / angle)) : Quat::Identity()) * q0;
    return x;
  }
};

using PoseFunction = std::function<Pose(double)>;

/// Twist [v; w] of a pose path at t (components of the frame the pose is measured in):
/// v = dp/dt, w = 2 vec(qdot q*), derivatives by a fourth-order central difference.
Vec6 differentiatedTwist(const PoseFunction& x, double t, double h) {
  const Pose m2 = x(t - 2 * h), m1 = x(t - h), p1 = x(t + h), p2 = x(t + 2 * h);
  const Pose x0 = x(t);
  auto aligned = [&](Quat q) {  // same hemisphere as x0.q
    if (q.coeffs().dot(x0.q.coeffs()) < 0) q.coeffs() *= -1.0;
    return q.coeffs();
  };
  const Vec3 pd = (m2.p - 8.0 * m1.p + 8.0 * p1.p - p2.p) / (12.0 * h);
  const Vec4 qd =
      (aligned(m2.q) - 8.0 * aligned(m1.q) + 8.0 * aligned(p1.q) - aligned(p2.q)) / (12.0 * h);
  const Quat qdot(qd[3], qd[0], qd[1], qd[2]);  // Eigen coeffs order: x, y, z, w
  const Quat w = qdot * x0.q.conjugate();
  Vec6 V;
  V << pd, 2.0 * w.vec();
  return V;
}

/// Acceleration [dv/dt; dw/dt] by a fourth-order central difference of differentiatedTwist.
Vec6 differentiatedAcceleration(const PoseFunction& x, double t, double h) {
  auto V = [&](double s) { return differentiatedTwist(x, s, h); };
  return (V(t - 2 * h) - 8.0 * V(t - h) + 8.0 * V(t + h) - V(t + 2 * h)) / (12.0 * h);
}

/// Pose composition with homogeneous matrices, independent of composePose.
Pose composedByMatrices(const Pose& x_ab, const Pose& x_bc) {
  Eigen::Matrix4d T_ab = Eigen::Matrix4d::Identity(), T_bc = Eigen::Matrix4d::Identity();
  T_ab.topLeftCorner<3, 3>() = x_ab.q.toRotationMatrix();
  T_ab.topRightCorner<3, 1>() = x_ab.p;
  T_bc.topLeftCorner<3, 3>() = x_bc.q.toRotationMatrix();
  T_bc.topRightCorner<3, 1>() = x_bc.p;
  const Eigen::Matrix4d T = T_ab * T_bc;
  Pose x;
  x.p = T.topRightCorner<3, 1>();
  x.q = Quat(Mat3(T.topLeftCorner<3, 3>()));
  return x;
}

}  // namespace

CheckResult checkAppendixB(const CheckContext& context) {
  CheckResult r;
  r.name = "appendix_b";
  r.title =
      "Appendix B (Eq. 45-51): frame composition of poses, twists and accelerations "
      "against finite differences of composed smooth motions";
  r.compared =
      "composePose / composeTwist / composeAcceleration / rotateSpatial / shiftTwist / "
      "shiftAcceleration vs homogeneous matrices and fourth-order central differences "
      "(h = 1e-3 s) of the composed pose path";
  r.metric =
      "relative error ||x - x_FD|| / max(||x_FD||, 1) (worst over Eq. 45-51, the "
      "holding form of Eq. 47)";
  r.unit = "relative error";
  r.tolerance = 1e-7;
  Rng rng(context.seedFor(r.name));
  const int samples = context.quick ? 40 : 400;
  const double h = 1e-3;
  Worst e45, e46, e47, e47_printed, e48, e49, e50, e51;
  std::vector<double> holding_47, printed_47;
  // The user's system: x_bc is each of its rigid grasp offsets and its tool offset in turn.
  std::vector<Pose> offsets;
  if (context.system) {
    for (const ArmParameters& a : context.system->model_under_test.arms) offsets.push_back(a.grasp);
    offsets.push_back(context.system->model_under_test.object.tool);
    r.compared += " (x_bc: the scenario's grasp and tool offsets)";
  }
  for (int k = 0; k < samples; ++k) {
    const SmoothFrameMotion ab = SmoothFrameMotion::random(rng);
    const SmoothFrameMotion bc = offsets.empty()
                                     ? SmoothFrameMotion::random(rng)
                                     : SmoothFrameMotion::fixed(offsets[k % offsets.size()]);
    const double t = uniform(rng, 0.0, 10.0);
    const std::string at = "sample " + std::to_string(k) + ", t = " + sci(t);
    const PoseFunction x_ab = [&](double s) { return ab.pose(s); };
    const PoseFunction x_bc = [&](double s) { return bc.pose(s); };
    const PoseFunction x_ac = [&](double s) { return composePose(ab.pose(s), bc.pose(s)); };
    const Pose P_ab = ab.pose(t), P_bc = bc.pose(t);
    const Vec6 V_ab = differentiatedTwist(x_ab, t, h), V_bc = differentiatedTwist(x_bc, t, h);
    const Vec6 A_ab = differentiatedAcceleration(x_ab, t, h);
    const Vec6 A_bc = differentiatedAcceleration(x_bc, t, h);
    // Eq. 45
    const Pose P_ac = composePose(P_ab, P_bc), P_ref = composedByMatrices(P_ab, P_bc);
    e45.update((P_ac.p - P_ref.p).norm() / std::max(P_ref.p.norm(), 1.0) +
                   detail::rotationAngle(P_ac.q, P_ref.q),
               at);
    // Eq. 46, 47 (holding and printed)
    const Vec6 V_fd = differentiatedTwist(x_ac, t, h);
    const Vec6 A_fd = differentiatedAcceleration(x_ac, t, h);
    e46.update((composeTwist(P_ab, V_ab, P_bc, V_bc) - V_fd).norm() / std::max(V_fd.norm(), 1.0),
               at);
    const double hold = (composeAcceleration(P_ab, V_ab, A_ab, P_bc, V_bc, A_bc) - A_fd).norm() /
                        std::max(A_fd.norm(), 1.0);
    const double printed =
        (composeAccelerationAsPrinted(P_ab, V_ab, A_ab, P_bc, V_bc, A_bc) - A_fd).norm() /
        std::max(A_fd.norm(), 1.0);
    e47.update(hold, at);
    e47_printed.update(printed, at);
    holding_47.push_back(hold);
    printed_47.push_back(printed);
    // Eq. 48-49, Case I: {B} fixed in {A}
    {
      const Pose fixed_ab = P_ab;
      const PoseFunction x_ac1 = [&](double s) { return composePose(fixed_ab, bc.pose(s)); };
      const Vec6 V1 = differentiatedTwist(x_ac1, t, h);
      const Vec6 A1 = differentiatedAcceleration(x_ac1, t, h);
      const Mat3 R_ab = P_ab.q.toRotationMatrix();
      e48.update(
          (rotateSpatial(R_ab, SpatialVelocity(V_bc)) - V1).norm() / std::max(V1.norm(), 1.0), at);
      e49.update(
          (rotateSpatial(R_ab, SpatialAcceleration(A_bc)) - A1).norm() / std::max(A1.norm(), 1.0),
          at);
    }
    // Eq. 50-51, Case II: {C} fixed in {B}
    {
      const Pose fixed_bc = P_bc;
      const PoseFunction x_ac2 = [&](double s) { return composePose(ab.pose(s), fixed_bc); };
      const Vec6 V2 = differentiatedTwist(x_ac2, t, h);
      const Vec6 A2 = differentiatedAcceleration(x_ac2, t, h);
      const Vec3 p_bc = P_ab.q * P_bc.p;
      e50.update((shiftTwist(p_bc, V_ab) - V2).norm() / std::max(V2.norm(), 1.0), at);
      e51.update((shiftAcceleration(p_bc, V_ab, A_ab) - A2).norm() / std::max(A2.norm(), 1.0), at);
    }
    ++r.samples;
  }
  const Worst* all[] = {&e45, &e46, &e47, &e48, &e49, &e50, &e51};
  const char* names[] = {"Eq. 45 pose",
                         "Eq. 46 twist",
                         "Eq. 47 acceleration (holding form)",
                         "Eq. 48 twist, Case I",
                         "Eq. 49 acceleration, Case I",
                         "Eq. 50 twist, Case II",
                         "Eq. 51 acceleration, Case II"};
  for (int i = 0; i < 7; ++i) {
    r.addRow(std::string(names[i]) + ": worst relative error", sci(all[i]->value));
    if (all[i]->value >= r.worst_error) {
      r.worst_error = all[i]->value;
      r.worst_at = std::string(names[i]) + ", " + all[i]->where;
    }
  }
  r.addRow("Eq. 47 as printed: worst relative error",
           sci(e47_printed.value) + " (" + e47_printed.where + ")");
  r.figures.push_back(histogramFigure(
      "eq47", "Eq. 47 against finite differences", "log10(relative error)",
      {{"form that holds (2 w x R v_bc)", holding_47}, {"as printed (w x R v_bc)", printed_47}},
      true));
  PrintedEquationResult p;
  p.equation = "Eq. 47";
  p.spot = "Coriolis term of the composed acceleration";
  p.printed_form = "upper-left block w_b x R of the ^B xd_bc term (w_b x R v_bc)";
  p.holding_form = "2 w_b x R v_bc (the full Coriolis acceleration)";
  p.printed_error = e47_printed.value;
  p.holding_error = e47.value;
  p.samples = r.samples;
  p.metric =
      "max ||a - a_FD|| / max(||a_FD||, 1), fourth-order central differences of the "
      "composed pose path";
  r.printed_equations.push_back(p);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// Eq. 6

CheckResult checkToolJacobian(const CheckContext& context) {
  CheckResult r;
  r.name = "tool_jacobian";
  r.title =
      "Eq. 6: the tool Jacobian J_e in Eq. 13, printed (+p_ot x) and holding (-p_ot x), "
      "against the Newton-Euler solve with a tool wrench";
  r.compared =
      "Eq. 13 re-solved with J_e^T h_e from toolJacobian / toolJacobianAsPrinted vs the "
      "independent Newton-Euler solve (-h_e acting at the tool point)";
  r.metric = "relative error of the object acceleration (holding form)";
  r.unit = "relative error";
  r.tolerance = 1e-10;
  Rng rng(context.seedFor(r.name));
  const int per_case = context.quick ? 4 : 32;
  Worst holding, printed;
  for (const detail::SystemFamily& family : detail::systemFamilies(context, false)) {
    {
      for (int k = 0; k < per_case * family.weight; ++k) {
        const detail::ModelPair models = family.models(rng);
        const CooperativeModel& model = models.tested;
        const ObjectState state = family.state(rng);
        const CooperativeInput input = family.input(rng, state);
        CooperativeData data(model);
        computeReducedModel(model, data, state, input);
        const NewtonEulerSolution ne =
            solveNewtonEuler(models.truth, weldedPlantState(models.truth, state), input);
        const Vec6 rest = data.h_xd - data.h_r + data.h_od + data.h_x_tilde - data.h_g -
                          (data.C + data.D) * state.twist - data.K * data.pose_error;
        const Eigen::LLT<Mat6> llt(data.H);
        const std::string at = family.label + " state " + std::to_string(k);
        holding.update(
            relativeError(llt.solve(rest - toolJacobian(data.p_ot).transpose() * input.tool_wrench),
                          ne.object_acceleration),
            at);
        printed.update(relativeError(llt.solve(rest - toolJacobianAsPrinted(data.p_ot).transpose() *
                                                          input.tool_wrench),
                                     ne.object_acceleration),
                       at);
        ++r.samples;
      }
    }
  }
  r.worst_error = holding.value;
  r.worst_at = holding.where;
  r.addRow("J_e = [I, -S(p_ot); 0, I] (holds): worst relative error", sci(holding.value));
  r.addRow("J_e = [I, +S(p_ot); 0, I] (printed): worst relative error",
           sci(printed.value) + " (" + printed.where + ")");
  PrintedEquationResult p;
  p.equation = "Eq. 6";
  p.spot = "sign of p_ot x in J_e (compare Eq. 9)";
  p.printed_form = "J_e = [I, +p_ot x; 0, I]";
  p.holding_form = "J_e = [I, -p_ot x; 0, I]";
  p.printed_error = printed.value;
  p.holding_error = holding.value;
  p.samples = r.samples;
  p.metric = "max relative error of the object acceleration of Eq. 13 vs the Newton-Euler solve";
  r.printed_equations.push_back(p);
  r.judge();
  return r;
}

// ---------------------------------------------------------------------------------------
// Grasp matrix

CheckResult checkGraspMatrix(const CheckContext& context) {
  CheckResult r;
  r.name = "grasp_matrix";
  r.title =
      "Eq. 11-12 and 23: grasp matrix G (6 x 6N), G G^+ = I, G^+ equals the SVD "
      "pseudo-inverse, the internal projector annihilates G^+ h";
  r.compared =
      "graspMatrix / graspPseudoInverse / applyGraspPseudoInverse / "
      "internalWrenchProjector / applyInternalWrenchProjector vs Eigen's JacobiSVD "
      "pseudo-inverse and the defining identities";
  r.metric =
      "worst of ||G G^+ - I||, ||G^+ - pinv_SVD(G)|| / ||pinv_SVD(G)||, ||P G^+ h|| / "
      "||G^+ h||, ||P P - P||, ||G P||, O(N) vs dense forms";
  r.unit = "norm of a dimensionless matrix error";
  r.tolerance = 1e-10;
  Rng rng(context.seedFor(r.name));
  const int per_n = context.quick ? 10 : 100;
  Worst identity, svd, annihilate, idempotent, null_space, fast, shape;
  // The user's system: its grasp points at random orientations of the object.
  const CooperativeModel* user = context.system ? &context.system->model_under_test : nullptr;
  const int n_first = user ? user->numArms() : 1, n_last = user ? user->numArms() : 8;
  for (int n = n_first; n <= n_last; ++n) {
    for (int k = 0; k < per_n * (user ? 8 : 1); ++k) {
      std::vector<Vec3> p(n);
      const Quat q = user ? randomQuat(rng) : Quat::Identity();
      for (int i = 0; i < n; ++i)
        p[i] = user ? Vec3(q * user->arms[i].grasp.p) : randomVec3(rng, 2.0);
      const std::string at = "N=" + std::to_string(n) + " sample " + std::to_string(k);
      const Mat6X G = graspMatrix(p);
      shape.update((G.rows() == 6 && G.cols() == 6 * n) ? 0.0 : 1.0, at);
      const MatX Gp = graspPseudoInverse(p);
      identity.update((G * Gp - Mat6::Identity()).norm(), at);
      const Eigen::JacobiSVD<MatX> svd_of_g(G, Eigen::ComputeThinU | Eigen::ComputeThinV);
      const VecX s = svd_of_g.singularValues();
      VecX s_inv = s;
      for (int i = 0; i < s.size(); ++i) s_inv[i] = s[i] > 1e-12 * s[0] ? 1.0 / s[i] : 0.0;
      const MatX pinv = svd_of_g.matrixV() * s_inv.asDiagonal() * svd_of_g.matrixU().transpose();
      svd.update((Gp - pinv).norm() / pinv.norm(), at);
      const MatX P = internalWrenchProjector(p);
      const Vec6 h_o = randomVec6(rng, 50.0);
      VecX h(6 * n), internal(6 * n);
      applyGraspPseudoInverse(p, h_o, h);
      fast.update((h - Gp * h_o).norm() / (Gp * h_o).norm(), at);
      annihilate.update((P * h).norm() / h.norm(), at);
      idempotent.update((P * P - P).norm(), at);
      null_space.update((G * P).norm() / G.norm(), at);
      VecX any(6 * n);
      for (int i = 0; i < n; ++i) any.segment<6>(6 * i) = randomVec6(rng, 10.0);
      applyInternalWrenchProjector(p, any, internal);
      fast.update((internal - P * any).norm() / std::max(any.norm(), 1.0), at);
      ++r.samples;
    }
  }
  const std::pair<const char*, const Worst*> all[] = {
      {"G is 6 x 6N (1 when not)", &shape},
      {"||G G^+ - I||", &identity},
      {"||G^+ - pinv_SVD(G)|| / ||pinv_SVD(G)||", &svd},
      {"||P G^+ h|| / ||G^+ h|| (distributed wrenches carry no internal wrench)", &annihilate},
      {"||P P - P||", &idempotent},
      {"||G P|| / ||G||", &null_space},
      {"O(N) forms vs dense, relative", &fast}};
  for (const auto& [name, w] : all) {
    r.addRow(name, sci(w->value));
    if (w->value >= r.worst_error) {
      r.worst_error = w->value;
      r.worst_at = std::string(name) + ", " + w->where;
    }
  }
  r.notes.push_back("Eq. 12 prints G as 6N x 6N; it is 6 x 6N (checked above).");
  r.judge();
  return r;
}

}  // namespace coop::verification
