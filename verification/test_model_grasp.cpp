// Grasp matrix (Eq. 11-12), its Moore-Penrose and weighted pseudo-inverses (Eq. 23) and the
// internal-wrench projector, against dense SVD / complete orthogonal decompositions.
#include <Eigen/QR>
#include <Eigen/SVD>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "coop/model/grasp.hpp"
#include "random_system.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr unsigned kSeed = 777u;

std::vector<Vec3> randomGraspPoints(Rng& rng, int n) {
  std::vector<Vec3> p(n);
  for (Vec3& v : p) v = randomVec3(rng, 2.0);
  return p;
}

/// Tolerance for results of a solve with G G^T: eps times its condition number, times a
/// margin.
double solveTolerance(const Mat6X& G) {
  const Eigen::JacobiSVD<MatX> svd(G);
  const auto& s = svd.singularValues();
  return 256 * kEps * (s(0) / s(s.size() - 1)) * (s(0) / s(s.size() - 1));
}

}  // namespace

TEST_CASE("Eq. 11-12: G is 6 x 6N with blocks G_i = (I 0, S(p_oi) I)", "[model][grasp]") {
  Rng rng(kSeed);
  for (int n = 1; n <= 8; ++n) {
    const std::vector<Vec3> p = randomGraspPoints(rng, n);
    const Mat6X G = graspMatrix(p);
    CHECK(G.rows() == 6);  // the print's "6N x 6N" is a misprint
    CHECK(G.cols() == 6 * n);
    const VecX h = VecX::Random(6 * n);
    Vec6 h_o = Vec6::Zero();  // Eq. 11 written out: sum of forces, sum of tau_i + p_oi x f_i
    for (int i = 0; i < n; ++i) {
      CHECK(G.block<6, 6>(0, 6 * i) == graspBlock(p[i]));
      h_o.head<3>() += h.segment<3>(6 * i);
      h_o.tail<3>() += h.segment<3>(6 * i + 3) + p[i].cross(h.segment<3>(6 * i));
    }
    CHECK((G * h - h_o).norm() <= 16 * kEps * (1.0 + h_o.norm()));
    CHECK((applyGraspMatrix(p, h) - h_o).norm() <= 16 * kEps * (1.0 + h_o.norm()));
  }
}

TEST_CASE("Eq. 23: G G^+ = I and G^+ equals the SVD pseudo-inverse", "[model][grasp]") {
  Rng rng(kSeed + 1);
  for (int n = 1; n <= 8; ++n) {
    for (int k = 0; k < 10; ++k) {
      const std::vector<Vec3> p = randomGraspPoints(rng, n);
      const Mat6X G = graspMatrix(p);
      const double tol = solveTolerance(G);
      INFO("N = " << n << ", tolerance " << tol);
      const MatX Gp = graspPseudoInverse(p);
      CHECK(Gp.rows() == 6 * n);
      CHECK(Gp.cols() == 6);
      CHECK((G * Gp - Mat6::Identity()).norm() <= tol);
      const MatX Gp_svd = Eigen::CompleteOrthogonalDecomposition<MatX>(G).pseudoInverse();
      CHECK((Gp - Gp_svd).norm() <= tol * Gp_svd.norm());
      // The O(N) application equals the dense product and the JacobiSVD least-norm solve.
      const Vec6 h_o = randomVec6(rng, 20.0);
      VecX h(6 * n);
      applyGraspPseudoInverse(p, h_o, h);
      const VecX h_svd =
          Eigen::JacobiSVD<MatX>(G, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(h_o);
      CHECK((h - h_svd).norm() <= tol * h_svd.norm());
      CHECK((h - Gp * h_o).norm() <= tol * h.norm());
      CHECK((applyGraspMatrix(p, h) - h_o).norm() <= tol * h_o.norm());
    }
  }
}

TEST_CASE("Eq. 23 for rigid grasps: the precomputed (G G^T)^O equals the per-call solve",
          "[model][grasp]") {
  Rng rng(kSeed + 5);
  for (int n = 1; n <= 8; ++n) {
    const std::vector<Vec3> p_O = randomGraspPoints(rng, n);
    const RigidGraspPseudoInverse pinv(p_O);
    for (int k = 0; k < 10; ++k) {
      const Mat3 R = randomQuat(rng).toRotationMatrix();
      std::vector<Vec3> p(n);
      for (int i = 0; i < n; ++i) p[i] = R * p_O[i];
      const double tol = solveTolerance(graspMatrix(p));
      const Vec6 h_o = randomVec6(rng, 20.0);
      VecX h(6 * n), h_rigid(6 * n);
      applyGraspPseudoInverse(p, h_o, h);
      pinv.apply(R, p, h_o, h_rigid);
      INFO("N = " << n << ", sample " << k);
      CHECK((h_rigid - h).norm() <= tol * h.norm());
      CHECK((applyGraspMatrix(p, h_rigid) - h_o).norm() <= tol * h_o.norm());
    }
  }
}

TEST_CASE("Internal-wrench projector: annihilates G^+ h, keeps the null space of G",
          "[model][grasp]") {
  Rng rng(kSeed + 2);
  for (int n = 1; n <= 8; ++n) {
    const std::vector<Vec3> p = randomGraspPoints(rng, n);
    const Mat6X G = graspMatrix(p);
    const double tol = solveTolerance(G);
    const MatX P = internalWrenchProjector(p);
    CHECK((P * P - P).norm() <= tol);          // idempotent
    CHECK((P - P.transpose()).norm() <= tol);  // orthogonal projector
    CHECK((G * P).norm() <= tol);              // internal wrenches do not move the object
    const double rank = P.trace();             // = dim null(G) = 6N - 6
    CHECK(std::abs(rank - (6.0 * n - 6.0)) <= tol * n);

    VecX distributed(6 * n), internal(6 * n);
    applyGraspPseudoInverse(p, randomVec6(rng, 20.0), distributed);
    applyInternalWrenchProjector(p, distributed, internal);
    CHECK(internal.norm() <= tol * distributed.norm());  // G^+ h_o carries no internal wrench
    // A squeeze (a vector of the null space) is kept, and any h splits into both parts.
    const VecX h = VecX::Random(6 * n);
    applyInternalWrenchProjector(p, h, internal);
    CHECK((internal - P * h).norm() <= tol * h.norm());
    VecX again(6 * n);
    applyInternalWrenchProjector(p, internal, again);
    CHECK((again - internal).norm() <= tol * h.norm());
    CHECK((G * (h - internal) - G * h).norm() <= tol * h.norm());
  }
}

TEST_CASE("Weighted pseudo-inverse: G h = h_o, optimal for its weights, W = I is G^+",
          "[model][grasp]") {
  Rng rng(kSeed + 3);
  for (int n = 1; n <= 8; ++n) {
    const std::vector<Vec3> p = randomGraspPoints(rng, n);
    const Mat6X G = graspMatrix(p);
    std::vector<Mat6> W(n), I(n, Mat6::Identity());
    MatX W_dense = MatX::Zero(6 * n, 6 * n);
    for (int i = 0; i < n; ++i) {
      const Mat6 B = Mat6::Random();
      W[i] = B * B.transpose() + 0.5 * Mat6::Identity();
      W_dense.block<6, 6>(6 * i, 6 * i) = W[i];
    }
    const double tol = 1e3 * solveTolerance(G);
    const Vec6 h_o = randomVec6(rng, 20.0);
    VecX h_w(6 * n), h_i(6 * n), h_plain(6 * n);
    applyWeightedGraspPseudoInverse(p, W, h_o, h_w);
    CHECK((G * h_w - h_o).norm() <= tol * h_o.norm());
    // Optimality of min h^T W h s.t. G h = h_o: W h lies in range(G^T), i.e. P W h = 0.
    const MatX P = internalWrenchProjector(p);
    CHECK((P * (W_dense * h_w)).norm() <= tol * (W_dense * h_w).norm());
    // Against the dense formula W^-1 G^T (G W^-1 G^T)^-1 h_o.
    const MatX Winv_Gt = W_dense.llt().solve(MatX(G.transpose()));
    const VecX h_dense = Winv_Gt * (G * Winv_Gt).llt().solve(h_o);
    CHECK((h_w - h_dense).norm() <= tol * h_dense.norm());
    applyWeightedGraspPseudoInverse(p, I, h_o, h_i);
    applyGraspPseudoInverse(p, h_o, h_plain);
    CHECK((h_i - h_plain).norm() <= tol * h_plain.norm());
  }
}

TEST_CASE("N = 1: G^+ = G^-1 and the projector is zero", "[model][grasp]") {
  Rng rng(kSeed + 4);
  for (int k = 0; k < 20; ++k) {
    const std::vector<Vec3> p = randomGraspPoints(rng, 1);
    const Mat6 G = graspMatrix(p);
    const double tol = solveTolerance(G);
    CHECK((graspPseudoInverse(p) - G.inverse()).norm() <= tol * G.inverse().norm());
    CHECK(internalWrenchProjector(p).norm() <= tol);
    // G^-1 of one grasp: [I, 0; -S(p), I] (the wrench shifted back to the grasp point).
    Mat6 G_inv = Mat6::Identity();
    G_inv.block<3, 3>(3, 0) = -skew(p[0]);
    CHECK((graspPseudoInverse(p) - G_inv).norm() <= tol);
  }
}
