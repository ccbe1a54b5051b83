// The reduced model of Eq. 13-17 against independent derivations: H (Eq. 14) assembled from
// the bodies' spatial inertias, C xd (Eq. 15) from Newton-Euler velocity products one arm at
// a time, the Christoffel property Hdot - 2C skew (Hdot by finite differences along the
// motion), and forward dynamics against a Newton-Euler solve of the object and N welded EE
// bodies (verification/support/newton_euler.hpp).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <limits>

#include "coop/model/cooperative.hpp"
#include "finite_differences.hpp"
#include "newton_euler.hpp"
#include "random_system.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
const double kSqrtEps = std::sqrt(kEps);
constexpr unsigned kSeed = 20240611u;

/// A_i = [I, (r x)^T; 0, I]: the twist of a point at r from the COM, built column by column
/// from cross products (independent of the model's skew/shiftTwist).
Mat6 pointTwistMap(const Vec3& r) {
  Mat6 A = Mat6::Identity();
  for (int j = 0; j < 3; ++j) A.block<3, 1>(0, 3 + j) = Vec3::Unit(j).cross(r);  // w x r
  return A;
}

/// diag(m I, J): spatial inertia of a body about its reference point, when that point is the
/// body's mass centre (true for the object COM and the EE bodies of design §3).
Mat6 bodyInertia(double m, const Mat3& J_world) {
  Mat6 M = Mat6::Zero();
  M.block<3, 3>(0, 0) = m * Mat3::Identity();
  M.block<3, 3>(3, 3) = J_world;
  return M;
}

Mat3 worldInertia(const Quat& q, const Mat3& J_body) {
  const Mat3 R = q.toRotationMatrix();
  return R * J_body * R.transpose();
}

/// H of Eq. 14 assembled independently: H_o + sum_i A_i^T M_i A_i.
Mat6 assembledInertia(const CooperativeModel& model, const ObjectState& state) {
  Mat6 H = bodyInertia(model.object.mass, worldInertia(state.pose.q, model.object.inertia));
  const Mat3 R_WO = state.pose.q.toRotationMatrix();
  for (const ArmParameters& arm : model.arms) {
    const Mat6 A = pointTwistMap(R_WO * arm.grasp.p);
    const Mat6 M = bodyInertia(arm.mass, worldInertia(state.pose.q * arm.grasp.q, arm.inertia));
    H += A.transpose() * M * A;
  }
  return H;
}

/// The velocity-product wrench about the COM, Newton-Euler one body at a time: the object's
/// w x J_o w; each EE's centripetal force m_i w x (w x r_i) at the grasp point and its
/// gyroscopic torque w x J_i w, shifted to the COM.
Vec6 velocityProductWrench(const CooperativeModel& model, const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  Vec6 c = Vec6::Zero();
  const Mat3 J_o = worldInertia(state.pose.q, model.object.inertia);
  c.tail<3>() += w.cross(J_o * w);
  const Mat3 R_WO = state.pose.q.toRotationMatrix();
  for (const ArmParameters& arm : model.arms) {
    const Vec3 r = R_WO * arm.grasp.p;
    const Vec3 f = arm.mass * w.cross(w.cross(r));
    const Mat3 J_i = worldInertia(state.pose.q * arm.grasp.q, arm.inertia);
    c.head<3>() += f;
    c.tail<3>() += w.cross(J_i * w) + r.cross(f);
  }
  return c;
}

/// Sum of the EE gyroscopic torques w x J_i^W w, which Eq. 14-15 leave out.
Vec3 armGyroscopicTorque(const CooperativeModel& model, const ObjectState& state) {
  const Vec3 w = state.twist.tail<3>();
  Vec3 tau = Vec3::Zero();
  for (const ArmParameters& arm : model.arms)
    tau += w.cross(worldInertia(state.pose.q * arm.grasp.q, arm.inertia) * w);
  return tau;
}

double relativeError(const Eigen::VectorXd& value, const Eigen::VectorXd& reference) {
  return (value - reference).norm() / reference.norm();
}

Eigen::VectorXd stack(const std::vector<Vec6>& v) {
  Eigen::VectorXd s(6 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s.segment<6>(6 * i) = v[i];
  return s;
}

}  // namespace

TEST_CASE("Eq. 14: H is symmetric positive definite and equals H_o + sum A_i^T M_i A_i",
          "[model][inertia]") {
  Rng rng(kSeed);
  double worst_assembly = 0.0, worst_energy = 0.0;
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      for (int k = 0; k < 25; ++k) {
        const CooperativeModel model = randomModel(rng, n, anisotropic);
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        CooperativeData data(model);
        computeArmKinematics(model, data, state, input);
        computeInertiaMatrix(model, data);
        INFO("N = " << n << ", anisotropic = " << anisotropic << ", sample " << k);

        const Mat6 H_ref = assembledInertia(model, state);
        const double scale = H_ref.norm();
        const double assembly = (data.H - H_ref).norm() / scale;
        worst_assembly = std::max(worst_assembly, assembly);
        CHECK(assembly <= 64 * kEps);
        CHECK((data.H - data.H.transpose()).norm() <= 16 * kEps * scale);
        const Eigen::SelfAdjointEigenSolver<Mat6> eig(data.H);
        CHECK(eig.eigenvalues().minCoeff() > 0.0);
        CHECK(Eigen::LLT<Mat6>(data.H).info() == Eigen::Success);

        // 1/2 xd^T H xd is the kinetic energy of all bodies, summed one at a time.
        const Vec3 v = state.twist.head<3>(), w = state.twist.tail<3>();
        double T = 0.5 * model.object.mass * v.squaredNorm() +
                   0.5 * w.dot(worldInertia(state.pose.q, model.object.inertia) * w);
        for (const ArmParameters& arm : model.arms) {
          const Vec3 v_i = v + w.cross(state.pose.q * arm.grasp.p);
          T += 0.5 * arm.mass * v_i.squaredNorm() +
               0.5 * w.dot(worldInertia(state.pose.q * arm.grasp.q, arm.inertia) * w);
        }
        const double energy = std::abs(0.5 * state.twist.dot(data.H * state.twist) - T) / T;
        worst_energy = std::max(worst_energy, energy);
        CHECK(energy <= 64 * kEps);
      }
    }
  }
  std::cout << "[Eq. 14] max ||H - (H_o + sum A^T M A)|| / ||H|| = " << worst_assembly
            << ", max kinetic-energy mismatch = " << worst_energy << " (400 states)\n";
}

TEST_CASE("Eq. 16: D equals sum A_i^T diag(d_i, delta_i) A_i", "[model][damping]") {
  Rng rng(kSeed + 1);
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      const CooperativeModel model = randomModel(rng, n, anisotropic);
      const ObjectState state = randomState(rng);
      CooperativeData data(model);
      computeArmKinematics(model, data, state, randomInput(rng, state, n));
      computeDampingMatrix(model, data);
      Mat6 D_ref = Mat6::Zero();
      for (const ArmParameters& arm : model.arms) {
        const Mat6 A = pointTwistMap(state.pose.q * arm.grasp.p);
        Mat6 D_i = Mat6::Zero();
        D_i.block<3, 3>(0, 0) = arm.damping;
        D_i.block<3, 3>(3, 3) = arm.rot_damping;
        D_ref += A.transpose() * D_i * A;
      }
      CHECK((data.D - D_ref).norm() <= 64 * kEps * D_ref.norm());
    }
  }
}

TEST_CASE("Eq. 15: C xd equals the Newton-Euler velocity products, arm by arm",
          "[model][coriolis]") {
  Rng rng(kSeed + 2);
  double worst_exact = 0.0, worst_printed_iso = 0.0, largest_printed_miss = 0.0;
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      for (int k = 0; k < 25; ++k) {
        const CooperativeModel model = randomModel(rng, n, anisotropic);
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        CooperativeData data(model);
        computeReducedModel(model, data, state, input);
        computeCoriolisMatrixAsPrinted(model, data, state);
        INFO("N = " << n << ", anisotropic = " << anisotropic << ", sample " << k);

        const Vec6 c_ref = velocityProductWrench(model, state);
        // natural size of a velocity product: ||H|| |w|^2
        const double scale = data.H.norm() * state.twist.tail<3>().squaredNorm();
        const double exact = (data.C * state.twist - c_ref).norm() / scale;
        worst_exact = std::max(worst_exact, exact);
        CHECK(exact <= 64 * kEps);

        // Eq. 15 as printed: right for isotropic J_i, misses sum w x J_i w otherwise.
        const Vec6 miss = data.C_as_printed * state.twist - c_ref;
        if (!anisotropic) {
          worst_printed_iso = std::max(worst_printed_iso, miss.norm() / scale);
          CHECK(miss.norm() <= 64 * kEps * scale);
        } else {
          Vec6 gyro = Vec6::Zero();
          gyro.tail<3>() = armGyroscopicTorque(model, state);
          CHECK((miss + gyro).norm() <= 64 * kEps * scale);  // the miss is exactly -w x J_i w
          CHECK(miss.norm() > 1e6 * kEps * scale);
          largest_printed_miss = std::max(largest_printed_miss, miss.norm() / c_ref.norm());
        }
      }
    }
  }
  std::cout << "[Eq. 15] max ||C xd - NE|| / (||H|| |w|^2): exact C " << worst_exact
            << ", printed C (isotropic J_i) " << worst_printed_iso << "\n"
            << "[Eq. 15] printed C with anisotropic J_i misses sum w x J_i w: up to "
            << largest_printed_miss << " of ||C xd|| (200 states)\n";
}

TEST_CASE("Eq. 15: Hdot - 2C is skew for the Christoffel-consistent C, not for the print",
          "[model][coriolis]") {
  Rng rng(kSeed + 3);
  const double h = 1e-3;  // fourth-order central difference: truncation ~h^4
  double worst_exact = 0.0, worst_christoffel = 0.0, worst_printed_quadratic = 0.0;
  double smallest_printed_sym = std::numeric_limits<double>::infinity(), largest_printed_sym = 0;
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      for (int k = 0; k < 15; ++k) {
        const CooperativeModel model = randomModel(rng, n, anisotropic);
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        CooperativeData data(model);
        computeReducedModel(model, data, state, input);
        computeCoriolisMatrixAsPrinted(model, data, state);
        INFO("N = " << n << ", anisotropic = " << anisotropic << ", sample " << k);

        const Mat6 Hdot = inertiaRate(model, state, input, h);
        const double scale = Hdot.norm();
        const Mat6 X = Hdot - 2.0 * data.C;
        const double exact = (X + X.transpose()).norm() / scale;
        worst_exact = std::max(worst_exact, exact);
        CHECK(exact <= kSqrtEps);
        // equivalently Hdot = C + C^T
        const double christoffel = (Hdot - data.C - data.C.transpose()).norm() / scale;
        worst_christoffel = std::max(worst_christoffel, christoffel);
        CHECK(christoffel <= kSqrtEps);

        const Mat6 X_printed = Hdot - 2.0 * data.C_as_printed;
        const double quadratic = std::abs(state.twist.dot(X_printed * state.twist)) /
                                 (scale * state.twist.squaredNorm());
        worst_printed_quadratic = std::max(worst_printed_quadratic, quadratic);
        CHECK(quadratic <= kSqrtEps);
        const double printed_sym = 0.5 * (X_printed + X_printed.transpose()).norm() / scale;
        smallest_printed_sym = std::min(smallest_printed_sym, printed_sym);
        largest_printed_sym = std::max(largest_printed_sym, printed_sym);
        CHECK(printed_sym > 1e3 * kSqrtEps);  // the print is not Christoffel-consistent
      }
    }
  }
  std::cout << "[Eq. 15] Christoffel-consistent C: max ||sym(Hdot - 2C)|| / ||Hdot|| = "
            << 0.5 * worst_exact << ", max ||Hdot - C - C^T|| / ||Hdot|| = " << worst_christoffel
            << "\n"
            << "[Eq. 15] printed C: max |xd^T (Hdot - 2C) xd| / (||Hdot|| |xd|^2) = "
            << worst_printed_quadratic << ", but ||sym(Hdot - 2C)|| / ||Hdot|| in ["
            << smallest_printed_sym << ", " << largest_printed_sym << "] (240 states)\n";
}

TEST_CASE("Eq. 15: C22 = rotC(H22) equals the body-by-body Christoffel sum", "[model][coriolis]") {
  // computeCoriolisMatrix forms C22 as the rotational term of H22 alone; the terms it stands
  // for, assembled here from the world-frame J's and grasp points: -S(w) sum m_i p_oi p_oi^T +
  // rotC(J_o + sum J_i), rotC(J) = (1/2)(S(w) J - J S(w) - S(J w)).
  Rng rng(kSeed + 11);
  double worst = 0.0;
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      for (int k = 0; k < 10; ++k) {
        const CooperativeModel model = randomModel(rng, n, anisotropic);
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        CooperativeData data(model);
        computeReducedModel(model, data, state, input);
        Mat3 P = Mat3::Zero(), J = data.J_o_W;
        for (int i = 0; i < n; ++i) {
          const Vec3& p = data.arms[i].p_oi;
          P += model.arms[i].mass * p * p.transpose();
          J += data.arms[i].J_W;
        }
        const Vec3 w = state.twist.tail<3>();
        const Mat3 rotC = 0.5 * (skew(w) * J - J * skew(w) - skew(J * w));
        const Mat3 expected = rotC - skew(w) * P;
        const double scale = w.norm() * (J.norm() + P.norm());
        const double error = (data.C.block<3, 3>(3, 3) - expected).norm() / scale;
        INFO("N = " << n << ", anisotropic = " << anisotropic << ", sample " << k);
        CHECK(error <= 64 * kEps);
        worst = std::max(worst, error);
      }
    }
  }
  std::cout << "[Eq. 15] C22 = rotC(H22) vs the body-by-body sum: max relative error " << worst
            << " (160 states)\n";
}

TEST_CASE("Newton-Euler solver: sanity on a case solvable by hand", "[model][newton-euler]") {
  // One arm grasping at the COM, no springs, no damping, no inputs, at rest: the object falls
  // with m_o g / (m_o + m_1) (the EE body is not under gravity) and the weld carries -m_1 a.
  ObjectParameters object;
  object.mass = 3.0;
  ArmParameters arm;
  arm.mass = 1.0;
  const CooperativeModel model = makeCooperativeModel(object, {arm});
  ObjectState state;
  CooperativeInput input(1);
  input.desired.pose = state.pose;
  const NewtonEulerSolution ne = solveNewtonEuler(model, weldedPlantState(model, state), input);
  const Vec3 a = model.gravity * (3.0 / 4.0);
  CHECK((ne.object_acceleration.head<3>() - a).norm() <= 16 * kEps * a.norm());
  CHECK(ne.object_acceleration.tail<3>().norm() <= 16 * kEps);
  CHECK((ne.grasp_wrenches[0].head<3>() + arm.mass * a).norm() <= 16 * kEps * a.norm());
  CHECK(ne.relative_residual <= 16 * kEps);
}

TEST_CASE("Eq. 13: forward dynamics equals the Newton-Euler solve of object + N welded EEs",
          "[model][forward]") {
  Rng rng(kSeed + 4);
  const int states_per_case = 64;  // 8 arm counts x 2 parameter kinds x 64 = 1024 states
  double worst_acc = 0.0, worst_wrench = 0.0, worst_ee = 0.0, worst_force = 0.0;
  double worst_residual = 0.0, worst_lean = 0.0, worst_free = 0.0, worst_free_vs_matrices = 0.0;
  double printed_c_aniso = 0.0, printed_c_iso = 0.0, printed_je = 0.0;
  int count = 0;
  for (int n = 1; n <= 8; ++n) {
    for (bool anisotropic : {false, true}) {
      for (int k = 0; k < states_per_case; ++k, ++count) {
        const CooperativeModel model = randomModel(rng, n, anisotropic);
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        CooperativeData data(model);
        forwardDynamics(model, data, state, input);
        const NewtonEulerSolution ne =
            solveNewtonEuler(model, weldedPlantState(model, state), input);
        INFO("seed " << kSeed + 4 << ", state " << count << ": N = " << n
                     << ", anisotropic = " << anisotropic);

        const double acc = relativeError(data.acceleration, ne.object_acceleration);
        // The lean evaluation (no arm motions, no grasp wrenches) on fresh data.
        CooperativeData lean(model);
        const double lean_acc =
            relativeError(forwardAcceleration(model, lean, state, input), ne.object_acceleration);
        worst_lean = std::max(worst_lean, lean_acc);
        CHECK(lean_acc <= 1e-10);
        // Without H, C, D, K: the same acceleration to rounding, and Newton-Euler's.
        CooperativeData free(model);
        const Vec6& free_acc = forwardAccelerationMatrixFree(model, free, state, input);
        const double free_vs_ne = relativeError(free_acc, ne.object_acceleration);
        const double free_vs_matrices = relativeError(free_acc, lean.acceleration);
        worst_free = std::max(worst_free, free_vs_ne);
        worst_free_vs_matrices = std::max(worst_free_vs_matrices, free_vs_matrices);
        CHECK(free_vs_ne <= 1e-10);
        CHECK(free_vs_matrices <= 1e-12);
        std::vector<Vec6> h(n), ee(n), F(n);
        for (int i = 0; i < n; ++i) {
          h[i] = data.arms[i].grasp_wrench;
          ee[i] = data.arms[i].actual.acceleration;
          F[i] = data.arms[i].impedance_force;
        }
        const double wrench = relativeError(stack(h), stack(ne.grasp_wrenches));
        const double ee_acc = relativeError(stack(ee), stack(ne.end_effector_accelerations));
        const double force = relativeError(stack(F), stack(ne.impedance_forces));
        worst_acc = std::max(worst_acc, acc);
        worst_wrench = std::max(worst_wrench, wrench);
        worst_ee = std::max(worst_ee, ee_acc);
        worst_force = std::max(worst_force, force);
        worst_residual = std::max(worst_residual, ne.relative_residual);
        CHECK(acc <= 1e-10);
        CHECK(wrench <= 1e-10);
        CHECK(ee_acc <= 1e-10);
        CHECK(force <= 1e-10);

        // Eq. 13 re-solved from the terms the model exposes, once as computed (must reproduce
        // the model's own solve), then with the printed C (Eq. 15) and the printed J_e (Eq. 6).
        const Vec6 inputs = data.h_xd - data.h_r + data.h_od + data.h_x_tilde - data.h_g -
                            data.D * state.twist - data.K * data.pose_error;
        const Vec6 JeT_he = toolJacobian(data.p_ot).transpose() * input.tool_wrench;
        const Eigen::LLT<Mat6> llt(data.H);
        const Vec6 resolved = llt.solve(inputs - JeT_he - data.C * state.twist);
        CHECK(relativeError(resolved, ne.object_acceleration) <= 1e-10);
        computeCoriolisMatrixAsPrinted(model, data, state);
        const double c_err = relativeError(
            llt.solve(inputs - JeT_he - data.C_as_printed * state.twist), ne.object_acceleration);
        (anisotropic ? printed_c_aniso : printed_c_iso) =
            std::max(anisotropic ? printed_c_aniso : printed_c_iso, c_err);
        const Vec6 JeT_he_printed =
            toolJacobianAsPrinted(data.p_ot).transpose() * input.tool_wrench;
        printed_je = std::max(
            printed_je, relativeError(llt.solve(inputs - JeT_he_printed - data.C * state.twist),
                                      ne.object_acceleration));
      }
    }
  }
  CHECK(printed_c_iso <= 1e-10);  // printed C is exact for isotropic J_i ...
  CHECK(printed_c_aniso > 1e-3);  // ... and not for anisotropic J_i
  CHECK(printed_je > 1e-3);       // J_e with +p_ot x (Eq. 6 as printed) is wrong
  std::cout << "[Eq. 13] reduced model vs Newton-Euler KKT at " << count
            << " random states (N = 1..8, isotropic and anisotropic):\n"
            << "  max relative error: acceleration " << worst_acc << " (forwardAcceleration "
            << worst_lean << ", forwardAccelerationMatrixFree " << worst_free << ", "
            << worst_free_vs_matrices << " from the matrix form), grasp wrenches " << worst_wrench
            << ", EE accelerations " << worst_ee << ", F_i " << worst_force << "; max KKT residual "
            << worst_residual << "\n"
            << "  with Eq. 15 as printed: max relative acceleration error " << printed_c_iso
            << " (isotropic J_i), " << printed_c_aniso << " (anisotropic J_i)\n"
            << "  with Eq. 6 as printed (+p_ot x): max relative acceleration error " << printed_je
            << "\n";
}
