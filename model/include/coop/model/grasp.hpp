// Rigid-grasp kinematics (Eq. 8-10) and the grasp matrix (Eq. 11-12) with its pseudo-inverses
// and the internal-wrench projector.
//
// The grasp matrix maps the stacked grasp wrenches [h_1; ...; h_N] (6N, world, each about its
// grasp point) to the wrench about the object COM (6): G = [G_1 ... G_N] with
// G_i = [I, 0; S(p_oi), I], p_oi = R_WO ^O p_oi the grasp point relative to the COM in world
// components. G is 6 x 6N (the print's "6N x 6N" under Eq. 12 is a misprint).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "coop/model/spatial.hpp"

namespace coop {

using MatX = Eigen::MatrixXd;                            ///< a dynamic matrix (e.g. G^+, 6N x 6)
using VecX = Eigen::VectorXd;                            ///< a dynamic vector (e.g. stacked h, 6N)
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;  ///< 6 x 6N: the grasp matrix G (Eq. 12)

/// Eq. 8-10: motion of end-effector frame {X_i} rigidly grasped at ^O x_i (pose of {X_i} in
/// {O}) from the object's motion (pose, twist, acceleration of {O} in {W}).
/// Eq. 8 is Eq. 45, Eq. 9 is Eq. 50 and Eq. 10 is Eq. 51 with {A} = {W}, {B} = {O}, {C} = {X_i}.
/// (Inline: it is in every control step and every reduced-plant evaluation; docs/performance.md.)
/// `p_oi` (3, world) = R_WO ^O p_oi, the grasp point relative to {O}'s origin, when the caller
/// has it (the controller forms R_WO once per step).
inline Motion rigidGraspMotion(const Motion& object, const Pose& grasp_O, const Vec3& p_oi) {
  Motion ee;
  ee.pose.p = object.pose.p + p_oi;           // Eq. 8 (composePose, Eq. 45, with p_oi kept)
  ee.pose.q = object.pose.q * grasp_O.q;      // Eq. 8
  ee.twist = shiftTwist(p_oi, object.twist);  // Eq. 9
  ee.acceleration = shiftAcceleration(p_oi, object.twist, object.acceleration);  // Eq. 10
  return ee;
}
/// rigidGraspMotion with p_oi = q_WO ^O p_oi.
inline Motion rigidGraspMotion(const Motion& object, const Pose& grasp_O) {
  return rigidGraspMotion(object, grasp_O, object.pose.q * grasp_O.p);
}

/// G_i = [I, 0; S(p_oi), I] (6 x 6), p_oi in world components (Eq. 11).
Mat6 graspBlock(const Vec3& p_oi);

/// Eq. 12: G = [G_1 ... G_N] (6 x 6N) for grasp points p_oi (world, relative to the COM).
Mat6X graspMatrix(const std::vector<Vec3>& p_oi);

/// Eq. 11: h_o = sum_i G_i h_i, with h stacked (6N).
Vec6 applyGraspMatrix(const std::vector<Vec3>& p_oi, const VecX& h_stacked);

/// Moore-Penrose pseudo-inverse applied to a wrench, Eq. 23: h = G^+ h_o (6N) with
/// G^+ = G^T (G G^T)^-1 and G G^T = sum_i G_i G_i^T, computed in O(N) without forming 6N x 6N
/// matrices. G has full row rank for every grasp set (G_i is invertible), N >= 1.
/// `h_stacked` must have size 6N; no allocation when it does.
void applyGraspPseudoInverse(const std::vector<Vec3>& p_oi, const Vec6& h_o, VecX& h_stacked);

/// Eq. 23 for grasp points fixed in the object (rigid grasps): G G^T = T (G G^T)^O T^T with
/// T = diag(R_WO, R_WO), so its inverse is computed once, for the points in {O}, and each
/// application is h = G^T T ((G G^T)^O)^-1 T^T h_o: no factorization per call. Equals
/// applyGraspPseudoInverse at the same points.
class RigidGraspPseudoInverse {
 public:
  /// p_oi_O: the grasp points ^O p_oi relative to the COM, object components (N >= 1).
  explicit RigidGraspPseudoInverse(const std::vector<Vec3>& p_oi_O);
  /// h = G^+ h_o (6N) at the orientation R_WO, with p_oi = R_WO ^O p_oi (world, the same
  /// points).
  void apply(const Mat3& R_WO, const std::vector<Vec3>& p_oi, const Vec6& h_o, VecX& h) const;

 private:
  Mat6 GGt_O_inverse_;  ///< ((G G^T)^O)^-1
};

/// Weighted pseudo-inverse applied to a wrench: h = W^-1 G^T (G W^-1 G^T)^-1 h_o, the
/// minimizer of sum_i h_i^T W_i h_i subject to G h = h_o. `weights` holds the N SPD blocks W_i
/// (6 x 6) of the block-diagonal W. With W_i = I it equals applyGraspPseudoInverse.
void applyWeightedGraspPseudoInverse(const std::vector<Vec3>& p_oi,
                                     const std::vector<Mat6>& weights, const Vec6& h_o,
                                     VecX& h_stacked);

/// The dense pseudo-inverse G^+ (6N x 6), for tests and reports (allocates).
MatX graspPseudoInverse(const std::vector<Vec3>& p_oi);

/// Internal-wrench part of stacked grasp wrenches: (I - G^+ G) h (6N), in O(N).
/// It is zero exactly when h carries no internal (squeezing) wrench.
void applyInternalWrenchProjector(const std::vector<Vec3>& p_oi, const VecX& h_stacked,
                                  VecX& h_internal);

/// The dense projector I - G^+ G (6N x 6N), for tests and reports (allocates).
MatX internalWrenchProjector(const std::vector<Vec3>& p_oi);

}  // namespace coop
