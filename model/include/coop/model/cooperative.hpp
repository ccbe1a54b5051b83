// The reduced cooperative model of Eq. 13:
//
//   H xdd_o + C xd_o + D xd_o + h_g + K (x_o - x_o^d) = h_x^d - h_r + h_o^d - J_e^T h_e + h~_x
//
// for an object (mass m_o, inertia J_o about its COM in {O}) rigidly grasped by N >= 1
// impedance-controlled arms (Eq. 7), each behaving as a virtual body of mass m_i and
// rotational inertia J_i (in its EE frame) driven by
//   F_i = M_i xdd_i^d + D_i (xd_i^d - xd_i) + K_i (x_i^d - x_i) + h_i^d + h~_i,
//   M_i xdd_i + [0; w x J_i w] = F_i - h_i                                 (Eq. 7, 38).
//
// Model/Data split (Pinocchio style): CooperativeModel holds the immutable parameters;
// CooperativeData holds every intermediate and result, preallocated for the model's N. Every
// algorithm is `algorithm(model, data, state, input)`, works on fixed-size Eigen types and
// performs no heap allocation.
//
// Frames: x_o is the object COM frame {O} in {W}; twists [v; w] and accelerations [a; alpha]
// are of the COM, world components; wrenches are world components about the point named.
// J_o and J_i rotate with their bodies; D_i, K_i and their rotational twins are world-frame
// matrices (3 x 3 SPD or PSD).
//
// coop/model/textbook.hpp transcribes the same equations directly, with dense matrices: the
// specification this fast implementation is tested against (verification/test_model_textbook.cpp)
// and the baseline of its speed guard (docs/performance.md).
//
// Where the print differs from the exact reduction (design §4), the exact form is computed
// and the printed one is offered beside it, named `...AsPrinted`:
//  - Eq. 14-15 leave out the gyroscopic terms of anisotropic J_i (w x J_i w); they are in
//    `coriolis` (exact) and the storage/inertia use J_i in world components.
//  - Eq. 15 gives the right C xd but C itself is not Christoffel-consistent (Hdot - 2C is not
//    skew); `coriolis` is built with the time derivative of S(p_oi), `coriolis_as_printed`
//    is Eq. 15.
//  - Eq. 6 prints +p_ot x in J_e; the form that holds is -p_ot x (as in Eq. 9).
#pragma once

#include <Eigen/Cholesky>
#include <functional>
#include <string>
#include <vector>

#include "coop/model/grasp.hpp"
#include "coop/model/spatial.hpp"

namespace coop {

/// Parameters of arm i (Eq. 7), immutable.
struct ArmParameters {
  std::string name;                   ///< unique, for files and messages (scenario order)
  Pose grasp;                         ///< ^O x_i: EE frame {X_i} in the object frame {O}
  double mass = 1.0;                  ///< m_i [kg]
  Mat3 inertia = Mat3::Identity();    ///< J_i [kg m^2] about the EE origin, in {X_i}
  Mat3 damping = Mat3::Zero();        ///< d_i [N s/m], world frame
  Mat3 stiffness = Mat3::Zero();      ///< k_i [N/m], world frame
  Mat3 rot_damping = Mat3::Zero();    ///< delta_i [N m s/rad], world frame
  Mat3 rot_stiffness = Mat3::Zero();  ///< kappa_i [N m/rad], world frame
};

/// Parameters of the object, immutable.
struct ObjectParameters {
  double mass = 1.0;                ///< m_o [kg]
  Mat3 inertia = Mat3::Identity();  ///< J_o [kg m^2] about the COM, in {O}
  Pose tool;                        ///< ^O x_t: tool frame {T} in {O}
};

/// The cooperative system's parameters. Construct with makeCooperativeModel, which validates.
struct CooperativeModel {
  ObjectParameters object;               ///< the carried object
  std::vector<ArmParameters> arms;       ///< the N >= 1 arms, in scenario order
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);  ///< g [m/s^2], world

  /// N, the number of arms.
  int numArms() const { return static_cast<int>(arms.size()); }
};

/// Validates the parameters (N >= 1, positive masses, SPD inertias, symmetric PSD damping and
/// stiffness, finite numbers, unit quaternions) and returns the model. Throws
/// std::invalid_argument naming the offending parameter.
CooperativeModel makeCooperativeModel(ObjectParameters object, std::vector<ArmParameters> arms,
                                      const Vec3& gravity = Vec3(0.0, 0.0, -9.81));

/// True when m is symmetric (to 1e-12 relative) and positive definite (LDLT with positive
/// pivots).
bool isSymmetricPositiveDefinite(const Mat3& m);
/// True when m is symmetric (to 1e-12 relative) and positive semi-definite.
bool isSymmetricPositiveSemiDefinite(const Mat3& m);
/// True when m is symmetric to 1e-12 relative.
bool isSymmetric(const Mat3& m);

/// Object state: pose of {O} (COM) in {W} and twist [v; w] of the COM (world).
struct ObjectState {
  Pose pose;              ///< x_o: p_o (COM, world) and q_o (R_WO)
  SpatialVelocity twist;  ///< xd_o = [v; w]: COM velocity and angular velocity (world)
};

/// Inputs of Eq. 13 for one evaluation. Sized for N arms by the constructor; reuse it.
struct CooperativeInput {
  /// Inputs for `num_arms` arms, all wrenches zero and the desired motion at rest at the origin.
  explicit CooperativeInput(int num_arms = 0)
      : arm_wrenches(num_arms), arm_disturbances(num_arms) {}

  Motion desired;                              ///< x_o^d, xd_o^d, xdd_o^d of {O} (world)
  std::vector<SpatialForce> arm_wrenches;      ///< h_i^d (N): world, about grasp point i
  SpatialForce tool_wrench;                    ///< h_e: wrench the tool exerts on the environment
                                               ///< (world, about the tool point); -h_e acts on {O}
  SpatialForce object_disturbance;             ///< h~_o: wrench on the object about its COM
  std::vector<SpatialForce> arm_disturbances;  ///< h~_i (N): world, about grasp point i
};

/// Inputs of Eq. 13 as a function of time and object state, for the plants' integrators
/// (reduced and reference alike): called at every derivative evaluation, it fills `input`
/// (already sized for N). Zero-order-held controller outputs are returned unchanged within a
/// control period; the environment wrench h_e is evaluated from the state continuously.
using InputFunction =
    std::function<void(double t, const ObjectState& state, CooperativeInput& input)>;

/// Per-arm intermediates. computeArmKinematics fills p_oi and p_oi_desired (all that the
/// object's acceleration needs); computeArmMotions fills the rest but grasp_wrench
/// (computeGraspWrenches).
struct ArmData {
  Vec3 p_oi = Vec3::Zero();          ///< grasp point relative to the COM, world (R_WO ^O p_oi)
  Vec3 p_oi_desired = Vec3::Zero();  ///< the same on the desired object (R_WO^d ^O p_oi)
  Mat3 J_W = Mat3::Zero();           ///< J_i in world components (R_WXi J_i R_WXi^T)
  Motion actual;                     ///< x_i, xd_i of {X_i} by Eq. 8-9 (acceleration: Eq. 10)
  Motion desired;                    ///< x_i^d, xd_i^d, xdd_i^d by Eq. 8-10 from the desired object
  SpatialForce spring_wrench;        ///< K_i (x_i^d - x_i): [k (p^d - p); -kappa e(q, q^d)]
  SpatialForce impedance_force;      ///< F_i of Eq. 7 (world, about the grasp point)
  SpatialAcceleration velocity_bias;  ///< b_i = [w x (w x p_oi); 0] of Eq. 10
  SpatialForce gyroscopic;            ///< [0; w x J_i w], the term Eq. 14-15 leave out
  SpatialForce grasp_wrench;          ///< h_i (Eq. 38): EE i on the object, about grasp pt
};

/// A 3 x 3 parameter that is either a scalar multiple of I or a full matrix (J_i, d_i, k_i,
/// delta_i, kappa_i, J_o), classified once from its matrix. Its products are scalar ones when it
/// is s I, so the evaluation needs no flag of its own per parameter.
class ScalarOrMatrix3 {
 public:
  ScalarOrMatrix3() = default;
  /// Classifies m: scalar when m == s I exactly (every off-diagonal entry 0, equal diagonal).
  explicit ScalarOrMatrix3(const Mat3& m);

  /// True when the parameter is scalar() I.
  bool isScalar() const { return is_scalar_; }
  /// s of s I. @pre isScalar()
  double scalar() const { return scalar_; }
  /// The parameter as a matrix, in either case.
  const Mat3& matrix() const { return matrix_; }
  /// The product with v (3): s v, or M v.
  Vec3 operator*(const Vec3& v) const {
    if (is_scalar_) return scalar_ * v;
    Vec3 r;
    r.noalias() = matrix_ * v;
    return r;
  }

 private:
  Mat3 matrix_ = Mat3::Zero();
  double scalar_ = 0.0;
  bool is_scalar_ = true;
};

/// Per-model constants of one arm, derived from its parameters once (CooperativeData's
/// constructor).
struct ArmConstants {
  Mat3 inertia_O = Mat3::Identity();  ///< R_OXi J_i R_OXi^T: J_i in object components
  ScalarOrMatrix3 inertia;            ///< J_i (in {X_i}; when scalar, the same in every frame)
  ScalarOrMatrix3 damping;            ///< d_i, world frame
  ScalarOrMatrix3 stiffness;          ///< k_i, world frame
  ScalarOrMatrix3 rot_damping;        ///< delta_i, world frame
  ScalarOrMatrix3 rot_stiffness;      ///< kappa_i, world frame
};

/// Per-model constants of the whole system (CooperativeData's constructor). Sums "over the
/// scalar arms" run over the arms whose parameter is a scalar multiple of I (ScalarOrMatrix3);
/// the others are added arm by arm in each evaluation.
struct ModelConstants {
  std::vector<ArmConstants> arms;            ///< per arm, in the model's order
  double total_mass = 0.0;                   ///< M = m_o + sum m_i (H11 = M I, Eq. 14)
  Vec3 mass_moment_O = Vec3::Zero();         ///< sum m_i ^O p_oi
  Mat3 mass_second_moment_O = Mat3::Zero();  ///< sum m_i ^O p_oi ^O p_oi^T
  Mat3 arm_inertia_sum_O = Mat3::Zero();     ///< sum_i R_OXi J_i R_OXi^T (object components)
  Mat3 inertia_sum_O = Mat3::Zero();         ///< J_o + arm_inertia_sum_O
  Vec3 damping_moment_O = Vec3::Zero();      ///< sum d_i ^O p_oi over the scalar d_i
  Vec3 stiffness_moment_O = Vec3::Zero();    ///< sum k_i ^O p_oi over the scalar k_i
  Mat3 damping_inertia_O =
      Mat3::Zero();                     ///< sum d_i (|^O p_oi|^2 I - ^O p_oi ^O p_oi^T), scalar d_i
  Mat3 H22_O = Mat3::Identity();        ///< lower-right block of H^O (Eq. 14 at R_WO = I)
  bool has_scalar_damping = false;      ///< some d_i is a (nonzero) multiple of I
  bool has_matrix_damping = false;      ///< some d_i is not a multiple of I
  bool has_matrix_stiffness = false;    ///< some k_i is not a multiple of I
  Mat3 damping_sum = Mat3::Zero();      ///< sum d_i (D11, Eq. 16)
  Mat3 rot_damping_sum = Mat3::Zero();  ///< sum delta_i (part of D22)
  Mat3 stiffness_sum = Mat3::Zero();    ///< sum k_i (K11, Eq. 17)
  Mat3 rot_stiffness_sum = Mat3::Zero();  ///< sum kappa_i (K22)
  ScalarOrMatrix3 object_inertia;         ///< J_o (in {O})
};

/// H^-1 (Eq. 14) without a factorization per evaluation. H is a congruence of a constant:
/// H = T H^O T^T with T = diag(R_WO, R_WO), where H^O, the inertia matrix in object components,
/// depends on the parameters only (the grasp points, J_o and the J_i all rotate with the
/// object). Its inverse is computed once (CooperativeData's constructor); each evaluation sets
/// R_WO, and solve(b) = T (H^O)^-1 T^T b.
struct InertiaInverse {
  /// H^-1 b = T (H^O)^-1 T^T b: the solution x of H x = b (6, world components) for the
  /// current R_WO.
  Vec6 solve(const Vec6& b) const { return applyRotatedOperator(R_WO, H_O_inverse, b); }

  Mat6 H_O_inverse = Mat6::Identity();  ///< (H^O)^-1, constant
  Mat3 R_WO = Mat3::Identity();         ///< object orientation of the current evaluation
};

/// Workspace and results of the reduced model, preallocated for the model's N. It caches
/// per-model constants (`constants`): use it only with the model it was constructed from (or
/// an identical copy), and construct a new one when the parameters change.
struct CooperativeData {
  /// Sizes every buffer for model.numArms() and derives `constants` (the only allocation).
  /// @pre `model` was validated by makeCooperativeModel.
  explicit CooperativeData(const CooperativeModel& model);

  std::vector<ArmData> arms;        ///< per arm (N), in the model's order
  ModelConstants constants;         ///< derived from the model once, by the constructor
  Mat3 R_WO = Mat3::Identity();     ///< object orientation
  Mat3 R_WOd = Mat3::Identity();    ///< desired object orientation
  Mat3 J_o_W = Mat3::Identity();    ///< J_o in world components (computeArmMotions)
  Vec3 p_ot = Vec3::Zero();         ///< tool point relative to the COM, world
  Vec6 pose_error = Vec6::Zero();   ///< x_o - x_o^d = [p_o - p_o^d; e(q_o, q_o^d)]
  Vec3 mass_moment = Vec3::Zero();  ///< sum m_i p_oi (world)

  Mat6 H = Mat6::Zero();             ///< Eq. 14 (with J in world components)
  Mat6 C = Mat6::Zero();             ///< Christoffel-consistent C incl. gyroscopic terms
  Mat6 C_as_printed = Mat6::Zero();  ///< Eq. 15 as printed (C_o22 = S(w) J_o)
  Mat6 D = Mat6::Zero();             ///< Eq. 16
  Mat6 K = Mat6::Zero();             ///< Eq. 17
  SpatialForce h_xd;                 ///< Eq. 18
  SpatialForce h_r;                  ///< Eq. 19
  SpatialForce h_od;                 ///< Eq. 20
  SpatialForce h_x_tilde;            ///< Eq. 21
  SpatialForce h_g;                  ///< gravity wrench [-m_o g; 0]
  SpatialForce tool_wrench_on_com;   ///< J_e^T h_e (Eq. 5-6, sign that holds)
  SpatialAcceleration acceleration;  ///< xdd_o = [a_COM; alpha] (world), Eq. 13 solved
  double storage = 0.0;              ///< V of Eq. 27

  /// H^-1 for the current orientation (see InertiaInverse; computeArmKinematics sets it):
  /// llt.solve(b) solves H x = b.
  InertiaInverse llt;
};

/// The kinematics that Eq. 13 needs: R_WO, R_WO^d, the tool point p_ot, the pose error
/// x_o - x_o^d, the grasp points p_oi and p_oi^d (Eq. 8, relative to the COM, world) and the
/// mass moment b = sum m_i p_oi, all in world components. Must run before the other
/// algorithms.
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms().
void computeArmKinematics(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input);

/// Eq. 8-10 for every arm, actual and desired (desired from input.desired by the rigid grasp),
/// J_i and J_o in world components, the per-arm spring wrench K_i (x_i^d - x_i), velocity bias
/// and gyroscopic term, and F_i of Eq. 7. Needs computeArmKinematics. Not needed for the
/// object's acceleration (forwardAcceleration leaves it out); computeGraspWrenches needs it.
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms(); computeArmKinematics ran at the same state and input.
void computeArmMotions(const CooperativeModel& model, CooperativeData& data,
                       const ObjectState& state, const CooperativeInput& input);

/// Eq. 14: H = H_o + sum_i A_i^T M_i A_i with A_i = [I, S_pi^T; 0, I], M_i = diag(m_i, J_i^W),
/// S_pi = S(p_oi).
/// @pre computeArmKinematics ran (data.R_WO, data.arms[i].p_oi).
void computeInertiaMatrix(const CooperativeModel& model, CooperativeData& data);

/// Christoffel-consistent C (Eq. 15 corrected): sum_i A_i^T M_i Adot_i, built with
/// d/dt S(p_oi) = S(w x p_oi), plus for every body (object and EEs) the rotational term
/// (1/2)(S(w) J^W - J^W S(w) - S(J^W w)). C xd equals the exact velocity-product wrench
/// (including the gyroscopic w x J_i w of anisotropic J_i) and Hdot - 2C is skew-symmetric.
/// Equal to rotC(H22) (see the .cpp). Needs computeInertiaMatrix (reads H22 from data.H).
/// @pre computeInertiaMatrix ran at the same state.
void computeCoriolisMatrix(const CooperativeModel& model, CooperativeData& data,
                           const ObjectState& state);

/// Eq. 15 as printed, with C_o22 = S(w) J_o^W (the object's gyroscopic term) and no J_i term.
/// C xd is right for isotropic J_i; Hdot - 2C is not skew-symmetric. Needs
/// computeArmKinematics.
/// @pre computeArmKinematics ran at the same state.
void computeCoriolisMatrixAsPrinted(const CooperativeModel& model, CooperativeData& data,
                                    const ObjectState& state);

/// Eq. 16: D = sum_i A_i^T diag(d_i, delta_i) A_i.
/// @pre computeArmKinematics ran.
void computeDampingMatrix(const CooperativeModel& model, CooperativeData& data);

/// Eq. 17: K = [sum k_i, 0; sum S_pi k_i, sum kappa_i] (not symmetric).
/// @pre computeArmKinematics ran.
void computeStiffnessMatrix(const CooperativeModel& model, CooperativeData& data);

/// Eq. 18-21, h_g and J_e^T h_e: the input wrenches of Eq. 13. h_r (Eq. 19) is evaluated with
/// the orientation part of x_oi - x_oi^d taken as e(q_i, q_i^d) - e(q_o, q_o^d), which is zero
/// for desired EE poses that follow from the rigid grasp: the rotational stiffness is all in
/// K (Eq. 17) and h_r has no orientation part.
/// @pre computeArmMotions ran at the same state and input.
void computeInputWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const CooperativeInput& input);

/// Every term of Eq. 13 (H, C, D, K, h_x^d, h_r, h_o^d, h~_x, h_g, J_e^T h_e) and the arms'
/// motions (computeArmMotions). Does not compute C_as_printed (see
/// computeCoriolisMatrixAsPrinted).
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms().
void computeReducedModel(const CooperativeModel& model, CooperativeData& data,
                         const ObjectState& state, const CooperativeInput& input);

/// One model evaluation: H, C, D, K and the input wrenches of Eq. 13 (all of
/// computeReducedModel but the arms' motions), then Eq. 13 solved for xdd_o
/// (data.acceleration, returned). What an integrator needs; the benchmark's evaluation.
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms().
const SpatialAcceleration& forwardAcceleration(const CooperativeModel& model, CooperativeData& data,
                                               const ObjectState& state,
                                               const CooperativeInput& input);

/// Eq. 13 solved for xdd_o (data.acceleration, returned) without forming H, C, D or K: their
/// products with xd and with the pose error are evaluated as wrenches (C xd = [w x (w x b);
/// w x (H22 w)], D xd = sum_i A_i^T D_i A_i xd, K (x_o - x_o^d) over the arms) and H^-1 is
/// applied through InertiaInverse. The same xdd_o as forwardAcceleration (to rounding) at a
/// fraction of the cost: what the reduced plant's integrator calls. The input wrenches enter
/// summed (one cross product per arm), not term by term. Fills the kinematics of
/// computeArmKinematics and data.acceleration; leaves H, C, D, K and computeInputWrenches'
/// separate terms as they were.
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms().
const SpatialAcceleration& forwardAccelerationMatrixFree(const CooperativeModel& model,
                                                         CooperativeData& data,
                                                         const ObjectState& state,
                                                         const CooperativeInput& input);

/// Forward dynamics: computeReducedModel, then solve Eq. 13 for xdd_o (data.acceleration) and
/// the grasp wrenches h_i of Eq. 38 (data.arms[i].grasp_wrench). Returns data.acceleration,
/// equal to forwardAcceleration's.
/// @pre `data` was constructed from `model`; state.pose.q is a unit quaternion; `input` is
/// sized for model.numArms().
const SpatialAcceleration& forwardDynamics(const CooperativeModel& model, CooperativeData& data,
                                           const ObjectState& state, const CooperativeInput& input);

/// Grasp wrenches h_i (Eq. 38) for a given object acceleration (after computeReducedModel).
/// @pre computeReducedModel ran at `state`; `acceleration` (6, [a_COM; alpha], world).
void computeGraspWrenches(const CooperativeModel& model, CooperativeData& data,
                          const ObjectState& state, const SpatialAcceleration& acceleration);

/// Eq. 27 as printed: V = 1/2 xd^T H xd + 1/2 (x_o - x_o^d)^T K (x_o - x_o^d) + x_o^T h_g,
/// with x_o - x_o^d = data.pose_error and x_o^T h_g = p_o . f_g. Needs computeReducedModel.
/// @pre computeReducedModel ran at `state` (reads H, K, h_g and the pose error).
double computeStorageFunction(const CooperativeModel& model, CooperativeData& data,
                              const ObjectState& state);

/// J_e (Eq. 6) in the form that holds: [I, -S(p_ot); 0, I], so J_e^T h_e shifts h_e from the
/// tool point to the COM. p_ot: tool point relative to the COM, world.
Mat6 toolJacobian(const Vec3& p_ot);
/// J_e exactly as printed in Eq. 6: [I, +S(p_ot); 0, I]. For verification only.
Mat6 toolJacobianAsPrinted(const Vec3& p_ot);

}  // namespace coop
