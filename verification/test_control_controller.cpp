// The system-level controller (Eq. 22-26): inverse dynamics against the model's forward
// dynamics, load distribution without internal wrench, kinematic coordination (Eq. 10 against
// finite differences of Eq. 8) and the frame chain through {C}.
#include <catch2/catch.hpp>

#include "coop/control/controller.hpp"
#include "coop/control/environment.hpp"
#include "random_system.hpp"

using namespace coop;
using namespace coop::control;
using coop::verification::Rng;

namespace {

ControllerParameters randomControllerParameters(Rng& rng) {
  ControllerParameters p;
  for (int j = 0; j < 6; ++j) {
    p.hic.mass[j] = verification::uniform(rng, 0.5, 2.0);
    p.hic.damping[j] = verification::uniform(rng, 0.0, 40.0);
    p.hic.stiffness[j] = verification::uniform(rng, 0.0, 400.0);
    p.hic.force_axis[j] = verification::uniform(rng, 0.0, 1.0) < 0.4;
  }
  p.constraint_frame.p = verification::randomVec3(rng, 2.0);
  p.constraint_frame.q = verification::randomQuat(rng);
  return p;
}

ToolReference randomReference(Rng& rng) {
  ToolReference r;
  r.pose.p = verification::randomVec3(rng, 1.0);
  r.pose.q = verification::randomQuat(rng);
  r.twist = verification::randomVec6(rng, 0.5);
  r.acceleration = verification::randomVec6(rng, 0.5);
  r.wrench = verification::randomVec6(rng, 20.0);
  return r;
}

double internalNorm(const std::vector<Vec3>& p_oi, const VecX& h) {
  VecX internal(h.size());
  applyInternalWrenchProjector(p_oi, h, internal);
  return internal.norm();
}

}  // namespace

TEST_CASE("Inverse dynamics round trip: forwardDynamics returns xdd_o^t", "[control][id]") {
  // With h_i^d = G^+ h_o^t, the desired motion equal to the state (x^d = x, xd^d = xd) and
  // xdd^d = xdd_o^t, and the same h_e in both, Eq. 13 gives back xdd_o^t (isotropic J_i: the
  // arms' local impedance controllers compensate their own inertia through M_i xdd_i^d).
  Rng rng(20240401);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 5;
    const CooperativeModel model = verification::randomModel(rng, n, false);
    const ObjectState state = verification::randomState(rng);
    const Vec6 xdd_t = verification::randomVec6(rng, 3.0);
    const Vec6 h_e = verification::randomVec6(rng, 20.0);
    const Vec6 h_o =
        objectInverseDynamics(model, state, state.pose.q.toRotationMatrix(), xdd_t, h_e);
    std::vector<Vec3> p_oi;
    for (const ArmParameters& a : model.arms) p_oi.push_back(state.pose.q * a.grasp.p);
    VecX h(6 * n);
    applyGraspPseudoInverse(p_oi, h_o, h);
    CooperativeInput input(n);
    input.desired.pose = state.pose;
    input.desired.twist = state.twist;
    input.desired.acceleration = xdd_t;
    for (int i = 0; i < n; ++i) input.arm_wrenches[i] = h.segment<6>(6 * i);
    input.tool_wrench = h_e;
    CooperativeData data(model);
    const Vec6 xdd = forwardDynamics(model, data, state, input);
    INFO("trial " << trial << " N = " << n);
    CHECK((xdd - xdd_t).norm() <= 1e-9 * (1.0 + xdd_t.norm()));
  }
}

TEST_CASE("Controller step: the commanded inputs reproduce its target acceleration",
          "[control][id]") {
  Rng rng(77);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + trial % 4;
    const CooperativeModel model = verification::randomModel(rng, n, false);
    CentralizedController controller(model, randomControllerParameters(rng));
    const ObjectState state = verification::randomState(rng);
    const Vec6 h_e = verification::randomVec6(rng, 20.0);
    const ControllerOutput& out = controller.step(0.0, state, h_e, randomReference(rng));
    CooperativeInput input(n);
    controller.fillInput(0.0, input);
    input.tool_wrench = h_e;
    CooperativeData data(model);
    const Vec6 xdd = forwardDynamics(model, data, state, input);
    INFO("trial " << trial);
    CHECK((xdd - out.object_acceleration_target).norm() <=
          1e-9 * (1.0 + out.object_acceleration_target.norm()));
    // Eq. 26 inverts Eq. 25: the tool acceleration implied by xdd_o^t (Eq. 51) is the HIC's.
    const Vec3 p_ot = state.pose.q * model.object.tool.p;
    const Vec6 tool_acc = shiftAcceleration(p_ot, state.twist, out.object_acceleration_target);
    CHECK((tool_acc - out.tool_acceleration_target).norm() <= 1e-10 * (1.0 + tool_acc.norm()));
    CHECK((rotateSpatial(RigidTransform(controller.parameters().constraint_frame).rotation(),
                         out.tool_acceleration_target_C) -
           out.tool_acceleration_target)
              .norm() <= 1e-10 * (1.0 + tool_acc.norm()));
  }
}

TEST_CASE("Load distribution: G h^d = h_o^t and no internal wrench (Eq. 23)", "[control][id]") {
  Rng rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 4;
    const CooperativeModel model = verification::randomModel(rng, n, trial % 2 == 1);
    ControllerParameters params = randomControllerParameters(rng);
    const ObjectState state = verification::randomState(rng);
    const Vec6 h_e = verification::randomVec6(rng, 20.0);
    const ToolReference ref = randomReference(rng);
    CentralizedController mp(model, params);
    const ControllerOutput& out = mp.step(0.0, state, h_e, ref);
    const double scale = 1.0 + out.object_wrench_target.norm();
    CHECK((applyGraspMatrix(mp.graspPoints(), out.arm_wrenches_stacked) - out.object_wrench_target)
              .norm() <= 1e-10 * scale);
    CHECK(internalNorm(mp.graspPoints(), out.arm_wrenches_stacked) <= 1e-10 * scale);
    // A random internal wrench is seen by the same check (it is not vacuous).
    VecX squeezed = out.arm_wrenches_stacked;
    VecX internal(6 * n);
    applyInternalWrenchProjector(mp.graspPoints(),
                                 verification::randomVec6(rng, 1.0).replicate(n, 1), internal);
    squeezed += internal;
    CHECK(internalNorm(mp.graspPoints(), squeezed) > 1e-3);

    // Weighted: still G h^d = h_o^t, and with W_i = I the Moore-Penrose result.
    params.distribution = LoadDistribution::Weighted;
    params.distribution_weights.assign(n, Mat6::Identity());
    CentralizedController weighted_identity(model, params);
    const VecX h_w = weighted_identity.step(0.0, state, h_e, ref).arm_wrenches_stacked;
    CHECK((h_w - out.arm_wrenches_stacked).norm() <= 1e-9 * scale);
    for (int i = 0; i < n; ++i)
      params.distribution_weights[i] = Vec6::Constant(1.0 + i).asDiagonal() * Mat6::Identity();
    CentralizedController weighted(model, params);
    const ControllerOutput& out_w = weighted.step(0.0, state, h_e, ref);
    CHECK((applyGraspMatrix(weighted.graspPoints(), out_w.arm_wrenches_stacked) -
           out_w.object_wrench_target)
              .norm() <= 1e-10 * scale);
  }
}

TEST_CASE("Kinematic coordination: Eq. 9-10 against finite differences of Eq. 8",
          "[control][coordination]") {
  Rng rng(99);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3;
    const CooperativeModel model = verification::randomModel(rng, n, false);
    CentralizedController controller(model, randomControllerParameters(rng));
    ObjectState state = verification::randomState(rng);
    controller.step(0.0, state, Vec6::Zero(), randomReference(rng));
    // A second step: the target state has been integrated once and carries velocity.
    const double t1 = controller.period();
    state = verification::randomState(rng);
    const ControllerOutput& out = controller.step(t1, state, Vec6::Zero(), randomReference(rng));
    // Central differences about t_k (the segment's start; tau = -h uses the same polynomial).
    const double h = 1e-6;
    const double t = t1;
    Motion m_minus, m_0, m_plus;
    controller.desiredAt(t - h, m_minus);
    controller.desiredAt(t, m_0);
    controller.desiredAt(t + h, m_plus);
    for (int i = 0; i < n; ++i) {
      const Pose& grasp = model.arms[i].grasp;
      const Pose x_minus = composePose(m_minus.pose, grasp);  // Eq. 8
      const Pose x_plus = composePose(m_plus.pose, grasp);
      const Motion at_t = rigidGraspMotion(m_0, grasp);  // Eq. 8-10
      const Motion v_minus = rigidGraspMotion(m_minus, grasp);
      const Motion v_plus = rigidGraspMotion(m_plus, grasp);
      const Vec3 v_fd = (x_plus.p - x_minus.p) / (2 * h);
      const Quat dq = x_plus.q * x_minus.q.conjugate();
      const Vec3 w_fd = 2.0 * dq.vec() / (2 * h) * (dq.w() < 0 ? -1.0 : 1.0);
      const Vec6 a_fd = (v_plus.twist - v_minus.twist) / (2 * h);
      INFO("trial " << trial << " arm " << i);
      CHECK((v_fd - at_t.twist.head<3>()).norm() <= 1e-6 * (1 + v_fd.norm()));
      CHECK((w_fd - at_t.twist.tail<3>()).norm() <= 1e-6 * (1 + w_fd.norm()));
      CHECK((a_fd - at_t.acceleration).norm() <= 1e-5 * (1 + a_fd.norm()));
    }
    // At t_k the controller's own per-arm output is the same Eq. 8-10 map.
    for (int i = 0; i < n; ++i) {
      const Motion expected = rigidGraspMotion(out.object_target, model.arms[i].grasp);
      CHECK((expected.pose.p - out.arm_desired[i].pose.p).norm() < 1e-12);
      CHECK((expected.acceleration - out.arm_desired[i].acceleration).norm() < 1e-10);
    }
  }
}

TEST_CASE("Target state: starts at the measurement and integrates xdd_o^t",
          "[control][coordination]") {
  Rng rng(3);
  const CooperativeModel model = verification::randomModel(rng, 3, false);
  CentralizedController controller(model, randomControllerParameters(rng));
  const ObjectState s0 = verification::randomState(rng);
  const ControllerOutput out0 = controller.step(0.0, s0, Vec6::Zero(), randomReference(rng));
  CHECK((out0.object_target.pose.p - s0.pose.p).norm() == 0.0);
  CHECK((out0.object_target.twist - s0.twist).norm() == 0.0);
  const double T = controller.period();
  const ObjectState s1 = verification::randomState(rng);  // the target ignores later states
  const ControllerOutput& out1 = controller.step(T, s1, Vec6::Zero(), randomReference(rng));
  const Vec6& a = out0.object_acceleration_target;
  CHECK(
      (out1.object_target.pose.p - (s0.pose.p + T * s0.twist.head<3>() + 0.5 * T * T * a.head<3>()))
          .norm() < 1e-14);
  CHECK((out1.object_target.twist - (s0.twist + T * a)).norm() < 1e-12);
  controller.reset();
  const ControllerOutput& out2 = controller.step(2 * T, s1, Vec6::Zero(), randomReference(rng));
  CHECK((out2.object_target.pose.p - s1.pose.p).norm() == 0.0);
}

TEST_CASE("Frames: motion in {C} and back", "[control][frames]") {
  Rng rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    Pose x_WC{verification::randomVec3(rng, 2.0), verification::randomQuat(rng)};
    Motion m;
    m.pose = {verification::randomVec3(rng, 2.0), verification::randomQuat(rng)};
    m.twist = verification::randomVec6(rng, 1.0);
    m.acceleration = verification::randomVec6(rng, 1.0);
    const Motion m_C = motionInFrame(x_WC, m);
    // Eq. 45 and 48-49 ({C} fixed in {W}) bring it back.
    Motion C_in_W;
    C_in_W.pose = x_WC;
    const Motion back = composeMotion(C_in_W, m_C);
    CHECK((back.pose.p - m.pose.p).norm() < 1e-12);
    CHECK(back.pose.q.angularDistance(m.pose.q) < 1e-12);
    CHECK((back.twist - m.twist).norm() < 1e-12);
    CHECK((back.acceleration - m.acceleration).norm() < 1e-12);
  }
}
