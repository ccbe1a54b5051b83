// The textbook implementation of the reduced cooperative model: Eq. 13-21 and Eq. 38
// transcribed directly, with dense 6 x 6 (and 6 x 6N) matrices, one arm at a time, no cached
// constants and no fast paths. It is the specification that the fast implementation
// (coop/model/cooperative.hpp) is tested against (verification/test_model_textbook.cpp), and
// the baseline of its speed guard: read it beside the paper.
//
// Every function takes the model's parameters, the object state and the inputs as they are and
// recomputes what it needs; it may allocate (the grasp matrix, the grasp-wrench list). Frames,
// units and sign conventions are those of cooperative.hpp. Where the print does not hold
// (design §4) the form that holds is transcribed, as the fast model computes it:
//  - M_i, J_o and J_i enter in world components, J^W = R J R^T with the body's own rotation;
//  - C is the Christoffel-consistent matrix, with the gyroscopic terms w x J w of every body
//    (Eq. 15 prints neither); coriolisMatrixAsPrinted is Eq. 15 as printed;
//  - h_r (Eq. 19) has no orientation part: x_oi - x_oi^d = [p_oi - p_oi^d; 0] for the rigid
//    grasp, the rotational stiffness is all in K (Eq. 17);
//  - J_e (Eq. 6) is [I, -S(p_ot); 0, I] (coop::toolJacobian);
//  - Eq. 7 and 38 carry the EE's gyroscopic torque: M_i xdd_i + [0; w x J_i w] = F_i - h_i.
#pragma once

#include <vector>

#include "coop/model/cooperative.hpp"
#include "coop/model/grasp.hpp"

namespace coop::textbook {

/// p_oi = R_WO ^O p_oi: grasp point i relative to the COM, world components (Eq. 8), on the
/// object pose `object`.
Vec3 graspPoint(const CooperativeModel& model, const Pose& object, int i);

/// A_i = [I, S_pi^T; 0, I] (Eq. 9): xd_i = A_i xd_o for the rigid grasp at p_oi (world).
Mat6 twistMap(const Vec3& p_oi);

/// Adot_i = [0, S(w x p_oi)^T; 0, 0]: the time derivative of A_i when p_oi rotates with w, so
/// that xdd_i = A_i xdd_o + Adot_i xd_o (Eq. 10).
Mat6 twistMapRate(const Vec3& p_oi, const Vec3& w);

/// J^W = R J R^T: a body-frame inertia in world components (R: the body's orientation).
Mat3 worldInertia(const Quat& q_WB, const Mat3& J_B);

/// H_o = diag(m_o I, J_o^W) (Eq. 5).
Mat6 objectInertia(const CooperativeModel& model, const ObjectState& state);

/// M_i = diag(m_i I, J_i^W), J_i^W with the EE orientation q_o (x) ^O q_i (Eq. 7).
Mat6 armInertia(const CooperativeModel& model, const ObjectState& state, int i);

/// D_i = diag(d_i, delta_i) (Eq. 7).
Mat6 armDamping(const CooperativeModel& model, int i);

/// Eq. 14 in the form it is derived in (Appendix A): H = H_o + sum_i A_i^T M_i A_i. Its blocks
/// are the print's: [m_o + sum m_i, sum m_i S_pi^T; sum S_pi m_i, J_o + sum S_pi m_i S_pi^T +
/// sum J_i].
Mat6 inertiaMatrix(const CooperativeModel& model, const ObjectState& state);

/// rotC(J) = (1/2)(S(w) J - J S(w) - S(J w)): the Christoffel-consistent velocity matrix of a
/// rotating body with world inertia J. rotC(J) w = w x J w, and rotC + rotC^T = d/dt J.
Mat3 rotationalCoriolis(const Mat3& J_W, const Vec3& w);

/// C in the form that holds (Eq. 15 corrected): C = C_o + sum_i (A_i^T M_i Adot_i +
/// A_i^T C_i A_i), with C_o = diag(0, rotC(J_o^W)) and C_i = diag(0, rotC(J_i^W)): the
/// velocity products of every body (including w x J_i w), and Hdot = C + C^T.
Mat6 coriolisMatrix(const CooperativeModel& model, const ObjectState& state);

/// Eq. 15 as printed, with C_o22 = S(w) J_o^W:
/// C = [0, sum m_i S_w S_pi^T; 0, C_o22 + sum S_pi m_i S_w S_pi^T].
Mat6 coriolisMatrixAsPrinted(const CooperativeModel& model, const ObjectState& state);

/// Eq. 16: D = [sum d_i, sum d_i S_pi^T; sum S_pi d_i, sum S_pi d_i S_pi^T + sum delta_i]
/// (= sum_i A_i^T D_i A_i).
Mat6 dampingMatrix(const CooperativeModel& model, const ObjectState& state);

/// Eq. 17: K = [sum k_i, 0; sum S_pi k_i, sum kappa_i].
Mat6 stiffnessMatrix(const CooperativeModel& model, const ObjectState& state);

/// The desired motion of EE i from the desired object motion by the rigid grasp (Eq. 8-10):
/// x_i^d = [p_o^d + p_oi^d; q_o^d (x) ^O q_i], xd_i^d = A_i^d xd_o^d,
/// xdd_i^d = A_i^d xdd_o^d + Adot_i^d xd_o^d, with p_oi^d = R_WO^d ^O p_oi.
Motion desiredArmMotion(const CooperativeModel& model, const CooperativeInput& input, int i);

/// The motion of EE i from the object's (Eq. 8-10), the object acceleration given.
Motion armMotion(const CooperativeModel& model, const ObjectState& state,
                 const Vec6& object_acceleration, int i);

/// Eq. 18: h_x^d = sum_i [m_i, 0; S_pi m_i, J_i] xdd_i^d + sum_i [d_i, 0; S_pi d_i, delta_i]
/// xd_i^d, with xd_i^d, xdd_i^d of desiredArmMotion and S_pi, J_i^W of the actual object.
Vec6 desiredMotionWrench(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input);

/// Eq. 19: h_r = sum_i [k_i, 0; S_pi k_i, kappa_i] (x_oi - x_oi^d), with
/// x_oi - x_oi^d = [p_oi - p_oi^d; 0] (the orientation part is zero for the rigid grasp).
Vec6 graspSpringWrench(const CooperativeModel& model, const ObjectState& state,
                       const CooperativeInput& input);

/// Eq. 20: h_o^d = sum_i [I, 0; S_pi, I] h_i^d.
Vec6 desiredArmWrench(const CooperativeModel& model, const ObjectState& state,
                      const CooperativeInput& input);

/// Eq. 21: h~_x = h~_o + sum_i [I, 0; S_pi, I] h~_i.
Vec6 disturbanceWrench(const CooperativeModel& model, const ObjectState& state,
                       const CooperativeInput& input);

/// h_g = [-m_o g; 0] (Eq. 5): gravity on the object (the EE bodies are not under gravity).
Vec6 gravityWrench(const CooperativeModel& model);

/// J_e^T h_e (Eq. 5-6, J_e of coop::toolJacobian): the tool wrench about the COM.
Vec6 toolWrenchOnCom(const CooperativeModel& model, const ObjectState& state,
                     const CooperativeInput& input);

/// Eq. 12: G = [G_1 ... G_N] (6 x 6N) with G_i = A_i^T = [I, 0; S_pi, I] (Eq. 11).
MatX graspMatrix(const CooperativeModel& model, const ObjectState& state);

/// Every term of Eq. 13 at one state and input.
struct Equation13Terms {
  Mat6 H;                   ///< Eq. 14 (6 x 6, world components)
  Mat6 C;                   ///< Eq. 15 in the form that holds (Christoffel-consistent)
  Mat6 D;                   ///< Eq. 16
  Mat6 K;                   ///< Eq. 17
  Vec6 h_xd;                ///< Eq. 18
  Vec6 h_r;                 ///< Eq. 19 (positional only)
  Vec6 h_od;                ///< Eq. 20
  Vec6 h_x_tilde;           ///< Eq. 21
  Vec6 h_g;                 ///< gravity wrench
  Vec6 tool_wrench_on_com;  ///< J_e^T h_e
  Vec6 pose_error;          ///< x_o - x_o^d = [p_o - p_o^d; e(q_o, q_o^d)]
};
/// Every term of Eq. 13 (Eq. 14-21, h_g, J_e^T h_e, the pose error) at `state` and `input`.
Equation13Terms equation13Terms(const CooperativeModel& model, const ObjectState& state,
                                const CooperativeInput& input);

/// Eq. 13 solved for xdd_o by a dense LU solve:
/// H xdd_o = h_x^d - h_r + h_o^d - J_e^T h_e + h~_x - h_g - C xd_o - D xd_o - K (x_o - x_o^d).
Vec6 forwardAcceleration(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input);

/// Eq. 7 for EE i: F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + K_i (x_i^d - x_i) + h_i^d + h~_i,
/// K_i (x_i^d - x_i) = [k_i (p_i^d - p_i); -kappa_i e(q_i, q_i^d)].
Vec6 impedanceForce(const CooperativeModel& model, const ObjectState& state,
                    const CooperativeInput& input, int i);

/// Forward dynamics: xdd_o (Eq. 13) and the grasp wrenches h_i of Eq. 38 (EE i on the object,
/// world, about grasp point i), h_i = F_i - M_i xdd_i - [0; w x J_i^W w] with xdd_i of Eq. 10.
struct Dynamics {
  Vec6 acceleration = Vec6::Zero();    ///< xdd_o = [a_COM; alpha] (Eq. 13), world
  std::vector<Vec6> grasp_wrenches;    ///< h_i (Eq. 38), N of them, about grasp point i
  std::vector<Vec6> impedance_forces;  ///< F_i (Eq. 7)
};
/// Eq. 13 and Eq. 38 at `state` and `input` (see Dynamics).
Dynamics forwardDynamics(const CooperativeModel& model, const ObjectState& state,
                         const CooperativeInput& input);

}  // namespace coop::textbook
