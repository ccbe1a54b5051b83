#include "coop/model/grasp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cassert>

namespace coop {

// Eq. 11
Mat6 graspBlock(const Vec3& p_oi) {
  Mat6 G_i = Mat6::Identity();
  G_i.block<3, 3>(3, 0) = skew(p_oi);
  return G_i;
}

// Eq. 12
Mat6X graspMatrix(const std::vector<Vec3>& p_oi) {
  const int n = static_cast<int>(p_oi.size());
  Mat6X G(6, 6 * n);
  for (int i = 0; i < n; ++i) G.block<6, 6>(0, 6 * i) = graspBlock(p_oi[i]);
  return G;
}

// Eq. 11
Vec6 applyGraspMatrix(const std::vector<Vec3>& p_oi, const VecX& h_stacked) {
  assert(h_stacked.size() == 6 * static_cast<Eigen::Index>(p_oi.size()));
  Vec6 h_o = Vec6::Zero();
  for (std::size_t i = 0; i < p_oi.size(); ++i)
    h_o += shiftWrench(p_oi[i], h_stacked.segment<6>(6 * i));
  return h_o;
}

namespace {
// G_i^T y = [y_f + S_i^T y_t; y_t] = [y_f - p_oi x y_t; y_t], written into h_i as halves
// (docs/performance.md).
template <class Segment>
void setGraspBlockTransposeTimes(const Vec3& p_oi, const Vec3& y_f, const Vec3& y_t,
                                 Segment&& h_i) {
  h_i.template head<3>() = y_f - p_oi.cross(y_t);
  h_i.template tail<3>() = y_t;
}
}  // namespace

// Eq. 23, G^+ = G^T (G G^T)^-1 with G G^T = sum_i G_i G_i^T = [n I, S(c)^T; S(c), E],
// c = sum p_oi, E = n I + sum S_i S_i^T = n I + sum (|p_oi|^2 I - p_oi p_oi^T), solved through
// the Schur complement of its upper-left block: Z = E - S(c) S(c)^T / n (3 x 3, SPD).
void applyGraspPseudoInverse(const std::vector<Vec3>& p_oi, const Vec6& h_o, VecX& h_stacked) {
  const int n = static_cast<int>(p_oi.size());
  assert(h_stacked.size() == 6 * n);
  const double inv_n = 1.0 / n;
  Vec3 c = Vec3::Zero();
  Mat3 Z = Mat3::Zero();
  double squared = 0.0;
  for (const Vec3& p : p_oi) {
    c += p;
    squared += p.squaredNorm();
    Z.noalias() -= p * p.transpose();
  }
  // Z = E - (|c|^2 I - c c^T) / n
  Z.noalias() += inv_n * c * c.transpose();
  Z.diagonal().array() += n + squared - inv_n * c.squaredNorm();
  // [n I, -S(c); S(c), E] [y_f; y_t] = [h_f; h_t]: y_t = Z^-1 (h_t - c x h_f / n),
  // y_f = (h_f + c x y_t) / n.
  Vec6 y;
  // Z = n I + sum S(p_oi - c/n) S(p_oi - c/n)^T (parallel axes) >= n I, well conditioned: its
  // closed-form (cofactor) inverse is accurate and cheaper than a factorization.
  y.tail<3>().noalias() = Z.inverse() * (h_o.tail<3>() - inv_n * c.cross(h_o.head<3>()));
  y.head<3>() = inv_n * (h_o.head<3>() + c.cross(y.tail<3>()));
  for (int i = 0; i < n; ++i)
    setGraspBlockTransposeTimes(p_oi[i], y.head<3>(), y.tail<3>(), h_stacked.segment<6>(6 * i));
}

RigidGraspPseudoInverse::RigidGraspPseudoInverse(const std::vector<Vec3>& p_oi_O) {
  const Mat6X G = graspMatrix(p_oi_O);
  const Mat6 GGt = G * G.transpose();
  GGt_O_inverse_ = Eigen::LLT<Mat6>(GGt).solve(Mat6::Identity());
}

// Eq. 23: y = T ((G G^T)^O)^-1 T^T h_o, h_i = G_i^T y
void RigidGraspPseudoInverse::apply(const Mat3& R_WO, const std::vector<Vec3>& p_oi,
                                    const Vec6& h_o, VecX& h) const {
  const int n = static_cast<int>(p_oi.size());
  assert(h.size() == 6 * n);
  const Vec6 y = applyRotatedOperator(R_WO, GGt_O_inverse_, h_o);
  const Vec3 y_f = y.head<3>(), y_t = y.tail<3>();
  for (int i = 0; i < n; ++i) setGraspBlockTransposeTimes(p_oi[i], y_f, y_t, h.segment<6>(6 * i));
}

void applyWeightedGraspPseudoInverse(const std::vector<Vec3>& p_oi,
                                     const std::vector<Mat6>& weights, const Vec6& h_o,
                                     VecX& h_stacked) {
  const int n = static_cast<int>(p_oi.size());
  assert(h_stacked.size() == 6 * n && static_cast<int>(weights.size()) == n);
  // G W^-1 G^T = sum_i G_i W_i^-1 G_i^T
  Mat6 GWGt = Mat6::Zero();
  for (int i = 0; i < n; ++i) {
    const Mat6 G_i = graspBlock(p_oi[i]);
    const Mat6 Winv_Gt = Eigen::LLT<Mat6>(weights[i]).solve(G_i.transpose());
    GWGt.noalias() += G_i * Winv_Gt;
  }
  const Vec6 y = Eigen::LLT<Mat6>(GWGt).solve(h_o);
  for (int i = 0; i < n; ++i) {
    Vec6 Gt_y;
    setGraspBlockTransposeTimes(p_oi[i], y.head<3>(), y.tail<3>(), Gt_y);
    h_stacked.segment<6>(6 * i) = Eigen::LLT<Mat6>(weights[i]).solve(Gt_y);
  }
}

MatX graspPseudoInverse(const std::vector<Vec3>& p_oi) {
  const Mat6X G = graspMatrix(p_oi);
  const Mat6 GGt = G * G.transpose();
  return G.transpose() * GGt.inverse();
}

void applyInternalWrenchProjector(const std::vector<Vec3>& p_oi, const VecX& h_stacked,
                                  VecX& h_internal) {
  applyGraspPseudoInverse(p_oi, applyGraspMatrix(p_oi, h_stacked), h_internal);
  h_internal = h_stacked - h_internal;
}

MatX internalWrenchProjector(const std::vector<Vec3>& p_oi) {
  const Mat6X G = graspMatrix(p_oi);
  const MatX Gp = graspPseudoInverse(p_oi);
  return MatX::Identity(G.cols(), G.cols()) - Gp * G;
}

}  // namespace coop
