// Reference (Simbody closed chain) versus reduced model (Eq. 13) at random states: object
// acceleration, grasp wrenches (Eq. 38 vs the weld reactions), the object's Newton-Euler
// equation with sum_i G_i h_i from the weld reactions (Eq. 11), and the reference's own
// consistency (impedance law, EE reactions, EE accelerations by Eq. 10, constraint errors).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>

#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"
#include "coop/reference/reference_model.hpp"
#include "coop/verification/reference_results.hpp"
#include "random_system.hpp"
#include "reference_systems.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

VecX stack(const std::vector<Vec6>& v) {
  VecX s(6 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s.segment<6>(6 * i) = v[i];
  return s;
}

struct Worst {
  double value = 0.0;
  std::string where;
  void update(double v, const std::string& at) {
    if (v > value || !std::isfinite(v)) {
      value = v;
      where = at;
    }
  }
};

}  // namespace

TEST_CASE("reference forward dynamics equals the reduced model at random states",
          "[reference][forward]") {
  const int models_per_case = 7;
  const int states_per_model = 10;
  Worst acc_err, wrench_err, newton_euler_err, impedance_err, reaction_err, ee_acc_err;
  Worst pos_err, vel_err, acc_cons_err;
  long samples = 0;
  Rng rng(20240613);
  for (int n = 1; n <= 8; ++n) {
    for (const bool anisotropic : {false, true}) {
      for (int m = 0; m < models_per_case; ++m) {
        const CooperativeModel model = randomPhysicalModel(rng, n, anisotropic);
        ReferenceModel reference(model);
        CooperativeData data(model);
        ReferenceEvaluation ref;
        for (int k = 0; k < states_per_model; ++k) {
          const ObjectState state = randomState(rng);
          const CooperativeInput input = randomInput(rng, state, n);
          const std::string at = "N=" + std::to_string(n) +
                                 (anisotropic ? " anisotropic" : " isotropic") + " model " +
                                 std::to_string(m) + " state " + std::to_string(k);
          reference.evaluate(state, input, ref);
          const Vec6 acc = forwardDynamics(model, data, state, input);
          ++samples;

          acc_err.update((ref.acceleration - acc).norm() / ref.acceleration.norm(), at);

          std::vector<Vec6> h_reduced(n);
          for (int i = 0; i < n; ++i) h_reduced[i] = data.arms[i].grasp_wrench;
          const VecX h_ref = stack(ref.grasp_wrenches);
          wrench_err.update((h_ref - stack(h_reduced)).norm() / h_ref.norm(), at);

          // Newton-Euler of the object about its COM with h_o = G h (Eq. 11) from the welds:
          //   m_o a = m_o g + f_o,   J_o^W alpha + w x J_o^W w = tau_o.
          std::vector<Vec3> p_oi(n);
          for (int i = 0; i < n; ++i) p_oi[i] = state.pose.q * model.arms[i].grasp.p;
          const Vec3 p_ot = state.pose.q * model.object.tool.p;
          const Vec6 h_o = applyGraspMatrix(p_oi, h_ref) + shiftWrench(p_ot, -input.tool_wrench) +
                           input.object_disturbance;
          const Mat3 R_WO = state.pose.q.toRotationMatrix();
          const Mat3 J_W = R_WO * model.object.inertia * R_WO.transpose();
          const Vec3 w = state.twist.tail<3>();
          Vec6 lhs;
          lhs.head<3>() = model.object.mass * (ref.acceleration.head<3>() - model.gravity);
          lhs.tail<3>() = J_W * ref.acceleration.tail<3>() + w.cross(J_W * w);
          const double ne_scale = std::max(lhs.norm(), h_o.norm());
          newton_euler_err.update((lhs - h_o).norm() / ne_scale, at);

          // The reference applies Eq. 7 from its own EE bodies; the reduced model from Eq. 8-9.
          double imp = 0.0, imp_scale = 0.0, react = 0.0, eeacc = 0.0, eeacc_scale = 0.0;
          for (int i = 0; i < n; ++i) {
            imp = std::max(imp, (ref.impedance_wrenches[i] - data.arms[i].impedance_force).norm());
            imp_scale = std::max(imp_scale, ref.impedance_wrenches[i].norm());
            react = std::max(react, (ref.end_effector_reactions[i] + ref.grasp_wrenches[i]).norm());
            // EE acceleration from the object's by Eq. 10 (Simbody's kinematics vs Eq. 51).
            const Vec6 a_i = shiftAcceleration(p_oi[i], state.twist, ref.acceleration);
            eeacc = std::max(eeacc, (ref.end_effector_accelerations[i] - a_i).norm());
            eeacc_scale = std::max(eeacc_scale, a_i.norm());
          }
          impedance_err.update(imp / imp_scale, at);
          reaction_err.update(react / h_ref.norm(), at);
          ee_acc_err.update(eeacc / eeacc_scale, at);
          pos_err.update(ref.constraint_errors.position, at);
          vel_err.update(ref.constraint_errors.velocity, at);
          acc_cons_err.update(ref.constraint_errors.acceleration, at);
        }
      }
    }
  }
  std::cout << "[reference vs reduced, " << samples << " random states, N 1..8]\n"
            << "  object acceleration  max rel err " << acc_err.value << " (" << acc_err.where
            << ")\n"
            << "  grasp wrenches       max rel err " << wrench_err.value << " (" << wrench_err.where
            << ")\n"
            << "  Newton-Euler (G h)   max rel res " << newton_euler_err.value << "\n"
            << "  impedance F_i        max rel err " << impedance_err.value << "\n"
            << "  EE reaction + h_i    max rel     " << reaction_err.value << "\n"
            << "  EE acc vs Eq. 10     max rel err " << ee_acc_err.value << "\n"
            << "  weld errors pos/vel/acc          " << pos_err.value << " / " << vel_err.value
            << " / " << acc_cons_err.value << "\n";

  nlohmann::json result = {{"check", "reference vs reduced forward dynamics at random states"},
                           {"samples", samples},
                           {"arms", "1..8"},
                           {"parameters", "isotropic and anisotropic (random_system.hpp)"},
                           {"object_acceleration_max_rel_error", acc_err.value},
                           {"object_acceleration_tolerance", 1e-9},
                           {"grasp_wrenches_max_rel_error", wrench_err.value},
                           {"grasp_wrenches_tolerance", 1e-8},
                           {"newton_euler_max_rel_residual", newton_euler_err.value},
                           {"impedance_wrench_max_rel_error", impedance_err.value},
                           {"ee_reaction_plus_grasp_wrench_max_rel", reaction_err.value},
                           {"ee_acceleration_vs_eq10_max_rel_error", ee_acc_err.value},
                           {"weld_position_error_max", pos_err.value},
                           {"weld_velocity_error_max", vel_err.value},
                           {"weld_acceleration_error_max", acc_cons_err.value}};
  writeResult("reference_forward_dynamics.json", result);

  CHECK(samples >= 1000);
  INFO("worst acceleration at " << acc_err.where);
  CHECK(acc_err.value <= 1e-9);
  INFO("worst grasp wrench at " << wrench_err.where);
  CHECK(wrench_err.value <= 1e-8);
  CHECK(newton_euler_err.value <= 1e-10);
  CHECK(impedance_err.value <= 1e-12);
  CHECK(reaction_err.value <= 1e-12);
  CHECK(ee_acc_err.value <= 1e-10);
  CHECK(pos_err.value <= 1e-12);
  CHECK(vel_err.value <= 1e-12);
  CHECK(acc_cons_err.value <= 1e-9);
}

TEST_CASE("grasp_joints: mobilizers gives the dynamics of the all-constraint closed chain",
          "[reference][forward][grasp_joints]") {
  // The same model and state, every EE welded by a Constraint::Weld vs arm 1 welded and arms
  // 2..N Weld-mobilized: object acceleration, every grasp wrench h_i (constraint force vs
  // mobilizer reaction), EE accelerations and EE reactions agree, and both equal the reduced
  // model (Eq. 13, Eq. 38).
  Rng rng(20261217);
  double acc = 0.0, wrench = 0.0, ee_acc = 0.0, reaction = 0.0, acc_reduced = 0.0,
         wrench_reduced = 0.0, reaction_sum = 0.0, mobilizer_power = 0.0;
  long samples = 0;
  for (const int n : {2, 3, 4}) {
    for (int m = 0; m < 3; ++m) {
      const CooperativeModel model = randomPhysicalModel(rng, n, true);
      ReferenceModel constraints(model, ReferenceGraspJoints::Constraints);
      ReferenceModel mobilizers(model, ReferenceGraspJoints::Mobilizers);
      CooperativeData data(model);
      ReferenceEvaluation a, b;
      for (int k = 0; k < 4; ++k) {
        const ObjectState state = randomState(rng);
        const CooperativeInput input = randomInput(rng, state, n);
        constraints.evaluate(state, input, a);
        mobilizers.evaluate(state, input, b);
        const Vec6 acc_model = forwardDynamics(model, data, state, input);
        ++samples;
        acc = std::max(acc, (b.acceleration - a.acceleration).norm() / a.acceleration.norm());
        const VecX h_a = stack(a.grasp_wrenches), h_b = stack(b.grasp_wrenches);
        wrench = std::max(wrench, (h_b - h_a).norm() / h_a.norm());
        const VecX ea_a = stack(a.end_effector_accelerations);
        ee_acc =
            std::max(ee_acc, (stack(b.end_effector_accelerations) - ea_a).norm() / ea_a.norm());
        const VecX r_a = stack(a.end_effector_reactions);
        reaction = std::max(reaction, (stack(b.end_effector_reactions) - r_a).norm() / r_a.norm());
        reaction_sum =
            std::max(reaction_sum, (stack(b.end_effector_reactions) + h_b).norm() / h_b.norm());
        acc_reduced = std::max(acc_reduced, (b.acceleration - acc_model).norm() / acc_model.norm());
        std::vector<Vec6> h_model(n);
        for (int i = 0; i < n; ++i) h_model[i] = data.arms[i].grasp_wrench;
        wrench_reduced = std::max(wrench_reduced, (h_b - stack(h_model)).norm() / h_b.norm());
        // Arm 1's weld is still a constraint: its errors are read and it does no work.
        mobilizer_power = std::max(mobilizer_power, std::abs(b.weld_power));
        CHECK(b.constraint_errors.position <= 1e-12);
        CHECK(b.constraint_errors.velocity <= 1e-12);
      }
    }
  }
  std::cout << "[grasp_joints mobilizers vs constraints, " << samples
            << " random states, N 2..4, anisotropic]\n"
            << "  object acceleration  max rel diff " << acc << "\n"
            << "  grasp wrenches       max rel diff " << wrench << "\n"
            << "  EE accelerations     max rel diff " << ee_acc << "\n"
            << "  EE reactions         max rel diff " << reaction << "\n"
            << "  EE reaction + h_i    max rel      " << reaction_sum << "\n"
            << "  vs reduced: acceleration " << acc_reduced << ", grasp wrenches " << wrench_reduced
            << "\n"
            << "  arm 1 weld power     max abs      " << mobilizer_power << "\n";
  CHECK(samples == 36);
  CHECK(acc <= 1e-9);
  CHECK(wrench <= 1e-9);
  CHECK(ee_acc <= 1e-9);
  CHECK(reaction <= 1e-9);
  CHECK(reaction_sum <= 1e-12);
  CHECK(acc_reduced <= 1e-9);
  CHECK(wrench_reduced <= 1e-9);
  CHECK(mobilizer_power <= 1e-9);
}

TEST_CASE("evaluateReference equals a reused ReferenceModel", "[reference][forward]") {
  Rng rng(7);
  const CooperativeModel model = randomPhysicalModel(rng, 3, true);
  ReferenceModel reference(model);
  for (int k = 0; k < 5; ++k) {
    const ObjectState state = randomState(rng);
    const CooperativeInput input = randomInput(rng, state, 3);
    const ReferenceEvaluation a = reference.evaluate(state, input);
    const ReferenceEvaluation b = evaluateReference(model, state, input);
    CHECK((a.acceleration - b.acceleration).norm() == 0.0);
    for (int i = 0; i < 3; ++i) CHECK((a.grasp_wrenches[i] - b.grasp_wrenches[i]).norm() == 0.0);
  }
}

TEST_CASE("the reference flips neither the quaternion sign nor the result",
          "[reference][forward]") {
  // q and -q are the same orientation: the reference must give the same dynamics.
  Rng rng(11);
  const CooperativeModel model = randomPhysicalModel(rng, 4, true);
  ReferenceModel reference(model);
  ObjectState state = randomState(rng);
  const CooperativeInput input = randomInput(rng, state, 4);
  const ReferenceEvaluation a = reference.evaluate(state, input);
  state.pose.q.coeffs() = -state.pose.q.coeffs();
  const ReferenceEvaluation b = reference.evaluate(state, input);
  CHECK((a.acceleration - b.acceleration).norm() <= 1e-12 * a.acceleration.norm());
}

TEST_CASE("the reference refuses bad states and inputs", "[reference][forward]") {
  Rng rng(3);
  const CooperativeModel model = randomPhysicalModel(rng, 2, false);
  ReferenceModel reference(model);
  const ObjectState state = randomState(rng);
  CooperativeInput input = randomInput(rng, state, 2);

  CooperativeInput short_input = input;
  short_input.arm_wrenches.pop_back();
  CHECK_THROWS_WITH(reference.evaluate(state, short_input), Catch::Contains("one entry per arm"));

  ObjectState nan_state = state;
  nan_state.twist[2] = std::nan("");
  CHECK_THROWS_WITH(reference.evaluate(nan_state, input), Catch::Contains("twist not finite"));

  ObjectState zero_q = state;
  zero_q.pose.q.coeffs().setZero();
  CHECK_THROWS_WITH(reference.evaluate(zero_q, input), Catch::Contains("quaternion"));

  input.tool_wrench[0] = INFINITY;
  CHECK_THROWS_WITH(reference.evaluate(state, input), Catch::Contains("tool_wrench"));

  CooperativeModel bad = model;
  bad.arms[0].mass = -1.0;
  CHECK_THROWS_WITH(ReferenceModel(bad), Catch::Contains("mass"));

  // SPD but not a rigid body's inertia (principal moments 0.3, 0.4, 3 break the triangle
  // inequality): the reduced model accepts it, Simbody cannot represent it.
  CooperativeModel non_physical = model;
  non_physical.arms[1].inertia = Vec3(0.3, 0.4, 3.0).asDiagonal();
  CHECK_THROWS_WITH(ReferenceModel(non_physical),
                    Catch::Contains("arms[1].impedance.inertia") && Catch::Contains("triangle"));
}
