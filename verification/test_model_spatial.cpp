// Spatial algebra of model/: roll-pitch-yaw, the orientation error of design §2, quaternion
// integration, the frame formulas of Appendix B (Eq. 45-51) and the rigid grasp (Eq. 8-10),
// each against an independent construction or against finite differences of composed poses
// along random smooth motions.
#include <catch2/catch.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <type_traits>

#include "coop/model/grasp.hpp"
#include "coop/model/spatial.hpp"
#include "random_system.hpp"

using namespace coop;
using namespace coop::verification;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
const double kSqrtEps = std::sqrt(kEps);
constexpr unsigned kSeed = 4551u;
constexpr int kTrials = 200;

/// exp of a rotation vector as a unit quaternion (explicit cos/sin).
Quat expRotation(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle == 0.0) return Quat::Identity();
  const Vec3 axis = phi / angle;
  return Quat(std::cos(0.5 * angle), std::sin(0.5 * angle) * axis.x(),
              std::sin(0.5 * angle) * axis.y(), std::sin(0.5 * angle) * axis.z());
}

/// A smooth motion with known derivatives at t = 0:
///   p(t) = p0 + v0 t + a0 t^2/2 + j t^3/6,   q(t) = exp(phi(t)) q0,
///   phi(t) = w0 t + alpha0 t^2/2 + beta t^3/6 (rotation vector in the frame's parent).
/// Then w(0) = w0 and wdot(0) = alpha0 + (1/2) w0 x w0 = alpha0, exactly.
struct SmoothMotion {
  Vec3 p0, v0, a0, jerk;
  Quat q0;
  Vec3 w0, alpha0, beta;

  Pose at(double t) const {
    Pose x;
    x.p = p0 + t * v0 + 0.5 * t * t * a0 + t * t * t / 6.0 * jerk;
    x.q = expRotation(t * w0 + 0.5 * t * t * alpha0 + t * t * t / 6.0 * beta) * q0;
    return x;
  }
  Vec6 twist() const { return (Vec6() << v0, w0).finished(); }
  Vec6 acceleration() const { return (Vec6() << a0, alpha0).finished(); }
  Motion motion() const {
    Motion m;
    m.pose = at(0.0);
    m.twist = twist();
    m.acceleration = acceleration();
    return m;
  }
};

SmoothMotion randomSmoothMotion(Rng& rng) {
  return SmoothMotion{randomVec3(rng, 3.0), randomVec3(rng, 2.0), randomVec3(rng, 2.0),
                      randomVec3(rng, 1.0), randomQuat(rng),      randomVec3(rng, 1.5),
                      randomVec3(rng, 2.0), randomVec3(rng, 1.0)};
}

/// Twist and acceleration of a pose trajectory at t = 0 by fourth-order central differences;
/// angular velocity and acceleration from quaternion differences, w = 2 vec(qdot (x) q^*),
/// wdot = 2 vec(qddot (x) q^*) (the scalar qdot (x) qdot^* drops out).
struct Derivatives {
  Vec6 twist;
  Vec6 acceleration;
};

template <class PoseAt>
Derivatives differentiate(PoseAt pose_at, double h) {
  Pose x[5];
  Vec4 q[5];
  for (int j = 0; j < 5; ++j) {
    x[j] = pose_at((j - 2) * h);
    q[j] = Vec4(x[j].q.w(), x[j].q.x(), x[j].q.y(), x[j].q.z());
  }
  for (int j = 0; j < 5; ++j)
    if (q[j].dot(q[2]) < 0.0) q[j] = -q[j];  // one continuous branch
  auto d1 = [h](const auto& f0, const auto& f1, const auto& f3, const auto& f4) {
    return ((f0 - 8.0 * f1 + 8.0 * f3 - f4) / (12.0 * h)).eval();
  };
  auto d2 = [h](const auto& f0, const auto& f1, const auto& f2, const auto& f3, const auto& f4) {
    return ((-f0 + 16.0 * f1 - 30.0 * f2 + 16.0 * f3 - f4) / (12.0 * h * h)).eval();
  };
  const Vec4 dq = d1(q[0], q[1], q[3], q[4]);
  const Vec4 ddq = d2(q[0], q[1], q[2], q[3], q[4]);
  const Quat q_conj = Quat(q[2][0], q[2][1], q[2][2], q[2][3]).conjugate();
  Derivatives d;
  d.twist << d1(x[0].p, x[1].p, x[3].p, x[4].p),
      2.0 * (Quat(dq[0], dq[1], dq[2], dq[3]) * q_conj).vec();
  d.acceleration << d2(x[0].p, x[1].p, x[2].p, x[3].p, x[4].p),
      2.0 * (Quat(ddq[0], ddq[1], ddq[2], ddq[3]) * q_conj).vec();
  return d;
}

constexpr double kStep = 2e-3;  // fourth-order: truncation ~h^4, rounding ~eps/h^2 ~ 1e-10

/// Finite-difference agreement: ||a - b|| <= sqrt(eps) (1 + ||b||).
bool fdClose(const Vec6& a, const Vec6& b) {
  return (a - b).norm() <= kSqrtEps * (1.0 + b.norm());
}

double rotationDistance(const Quat& a, const Quat& b) {
  return (a.toRotationMatrix() - b.toRotationMatrix()).norm();
}

}  // namespace

TEST_CASE("Finite-difference harness recovers the analytic derivatives of a smooth motion",
          "[model][spatial]") {
  Rng rng(kSeed);
  for (int k = 0; k < kTrials; ++k) {
    const SmoothMotion m = randomSmoothMotion(rng);
    const Derivatives d = differentiate([&](double t) { return m.at(t); }, kStep);
    CHECK(fdClose(d.twist, m.twist()));
    CHECK(fdClose(d.acceleration, m.acceleration()));
  }
}

TEST_CASE("skew(a) b = a x b", "[model][spatial]") {
  Rng rng(kSeed + 1);
  const Vec3 a = randomVec3(rng, 2.0), b = randomVec3(rng, 2.0);
  CHECK((skew(a) * b - a.cross(b)).norm() <= 4 * kEps * a.norm() * b.norm());
  CHECK((skew(a) + skew(a).transpose()).norm() == 0.0);
  const Vec4 wxyz(0.1, 0.2, 0.3, 0.4);
  CHECK(quatFromWxyz(wxyz).w() == 0.1);
  CHECK(quatFromWxyz(wxyz).z() == 0.4);
  CHECK(quatToWxyz(quatFromWxyz(wxyz)) == wxyz);
}

TEST_CASE("quatFromRpyDeg equals Rz(yaw) Ry(pitch) Rx(roll) from explicit cos/sin",
          "[model][spatial]") {
  auto Rx = [](double a) {
    Mat3 R;
    R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return R;
  };
  auto Ry = [](double a) {
    Mat3 R;
    R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return R;
  };
  auto Rz = [](double a) {
    Mat3 R;
    R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return R;
  };
  Rng rng(kSeed + 2);
  const double deg = M_PI / 180.0;
  for (int k = 0; k < kTrials; ++k) {
    const Vec3 rpy_deg = randomVec3(rng, 180.0);
    const Mat3 R = Rz(rpy_deg.z() * deg) * Ry(rpy_deg.y() * deg) * Rx(rpy_deg.x() * deg);
    const Quat q = quatFromRpyDeg(rpy_deg);
    CHECK(std::abs(q.norm() - 1.0) <= 4 * kEps);
    CHECK((q.toRotationMatrix() - R).norm() <= 16 * kEps);
  }
  // Hand cases: yaw 90 maps X to Y, roll 90 maps Y to Z, pitch 90 maps Z to X.
  CHECK((quatFromRpyDeg(Vec3(0, 0, 90)) * Vec3::UnitX() - Vec3::UnitY()).norm() <= 4 * kEps);
  CHECK((quatFromRpyDeg(Vec3(90, 0, 0)) * Vec3::UnitY() - Vec3::UnitZ()).norm() <= 4 * kEps);
  CHECK((quatFromRpyDeg(Vec3(0, 90, 0)) * Vec3::UnitZ() - Vec3::UnitX()).norm() <= 4 * kEps);
  // Fixed axes X then Y then Z: roll 90 then yaw 90 takes Y to Z (roll), Z stays (yaw).
  CHECK((quatFromRpyDeg(Vec3(90, 0, 90)) * Vec3::UnitY() - Vec3::UnitZ()).norm() <= 4 * kEps);
}

TEST_CASE("orientationError: zero at q_d, sign, 2 sin(theta/2) axis, q -> -q invariance",
          "[model][spatial]") {
  Rng rng(kSeed + 3);
  for (int k = 0; k < kTrials; ++k) {
    const Quat q_d = randomQuat(rng);
    CHECK(orientationError(q_d, q_d).norm() <= 4 * kEps);
    const Vec3 axis = randomVec3(rng, 1.0).normalized();
    const double theta = uniform(rng, 0.01, M_PI - 0.01);
    // q is q_d turned by theta about the world axis: e = 2 sin(theta/2) axis, so -kappa e
    // turns q back towards q_d.
    const Quat q = expRotation(theta * axis) * q_d;
    const Vec3 e = orientationError(q, q_d);
    CHECK((e - 2.0 * std::sin(0.5 * theta) * axis).norm() <= 16 * kEps);
    CHECK(e.dot(axis) > 0.0);
    // Beyond pi the error takes the short way round: -2 sin(theta/2) axis.
    const Quat q_far = expRotation((2.0 * M_PI - theta) * axis) * q_d;
    CHECK((orientationError(q_far, q_d) + 2.0 * std::sin(0.5 * theta) * axis).norm() <= 64 * kEps);
    // Both quaternions of a rotation give the same error.
    const Quat minus_q(-q.w(), -q.x(), -q.y(), -q.z());
    const Quat minus_qd(-q_d.w(), -q_d.x(), -q_d.y(), -q_d.z());
    CHECK((orientationError(minus_q, q_d) - e).norm() <= 4 * kEps);
    CHECK((orientationError(q, minus_qd) - e).norm() <= 4 * kEps);
    CHECK((orientationError(minus_q, minus_qd) - e).norm() <= 4 * kEps);
    // World frame: a common right factor drops out, a common left rotation rotates e.
    const Quat r = randomQuat(rng);
    CHECK((orientationError(q * r, q_d * r) - e).norm() <= 16 * kEps);
    CHECK((orientationError(r * q, r * q_d) - r.toRotationMatrix() * e).norm() <= 16 * kEps);
    // poseError stacks the position difference and e.
    Pose x, x_d;
    x.p = randomVec3(rng, 1.0);
    x.q = q;
    x_d.p = randomVec3(rng, 1.0);
    x_d.q = q_d;
    const Vec6 pe = poseError(x, x_d);
    CHECK(pe.head<3>() == x.p - x_d.p);
    CHECK((pe.tail<3>() - e).norm() <= 4 * kEps);
  }
}

TEST_CASE("rotationalSpringPotential is the potential of the torque -kappa e", "[model][spatial]") {
  // d/dt V(q(t), q_d) along q(t) = exp(w t) q equals -tau . w with tau = -kappa e.
  Rng rng(kSeed + 4);
  const double h = 1e-4;
  for (int k = 0; k < kTrials; ++k) {
    const double kappa = uniform(rng, 0.5, 20.0);
    const Quat q = randomQuat(rng), q_d = randomQuat(rng);
    const Vec3 w = randomVec3(rng, 2.0);
    auto V = [&](double t) {
      return rotationalSpringPotential(kappa, expRotation(t * w) * q, q_d);
    };
    const double Vdot = (V(-2 * h) - 8 * V(-h) + 8 * V(h) - V(2 * h)) / (12 * h);
    const double power = kappa * orientationError(q, q_d).dot(w);
    CHECK(std::abs(Vdot - power) <= kSqrtEps * (1.0 + kappa * w.norm()));
  }
  CHECK(rotationalSpringPotential(3.0, Quat::Identity(), Quat::Identity()) == 0.0);
}

TEST_CASE("integrateQuaternion: exact rotation by a constant world angular velocity",
          "[model][spatial]") {
  Rng rng(kSeed + 5);
  for (int k = 0; k < kTrials; ++k) {
    const Quat q = randomQuat(rng);
    const Vec3 w = randomVec3(rng, 3.0);
    const double dt = uniform(rng, 0.0, 2.0);
    const Quat q1 = integrateQuaternion(q, w, dt);
    CHECK(std::abs(q1.norm() - 1.0) <= 4 * kEps);
    CHECK(rotationDistance(q1, expRotation(w * dt) * q) <= 16 * kEps);
    // Semigroup: two steps equal one.
    const double dt2 = uniform(rng, 0.0, 1.0);
    CHECK(rotationDistance(integrateQuaternion(q1, w, dt2), integrateQuaternion(q, w, dt + dt2)) <=
          64 * kEps);
    // Its angular velocity is w in world components (not body components).
    const Derivatives d = differentiate(
        [&](double t) {
          Pose x;
          x.q = integrateQuaternion(q, w, t);
          return x;
        },
        kStep);
    CHECK((d.twist.tail<3>() - w).norm() <= kSqrtEps * (1.0 + w.norm()));
  }
  const Quat q = randomQuat(rng);
  CHECK(integrateQuaternion(q, Vec3::Zero(), 0.3).coeffs() == q.coeffs());
}

TEST_CASE("integrateQuaternion: exact at small angles too (its series branch, half angle < 1e-2)",
          "[model][spatial]") {
  Rng rng(kSeed + 11);
  // Half angles from 1e-9 to 5e-2 rad, on both sides of the branch at 1e-2.
  for (double half : {1e-9, 1e-6, 1e-4, 3e-3, 9.9e-3, 1.01e-2, 5e-2}) {
    for (int k = 0; k < 20; ++k) {
      const Quat q = randomQuat(rng);
      const Vec3 axis = randomVec3(rng, 1.0).normalized();
      const double dt = uniform(rng, 1e-4, 1e-2);
      const Vec3 w = (2.0 * half / dt) * axis;
      const Quat q1 = integrateQuaternion(q, w, dt);
      INFO("half angle " << half);
      CHECK(std::abs(q1.norm() - 1.0) <= 4 * kEps);
      CHECK(rotationDistance(q1, expRotation(w * dt) * q) <= 16 * kEps);
    }
  }
}

TEST_CASE("normalizedQuaternion: unit and the same direction, near unit norm and far from it",
          "[model][spatial]") {
  Rng rng(kSeed + 12);
  // |q|^2 - 1 from 1e-15 to 0.5, on both sides of the series branch at 1e-6.
  for (double d : {1e-15, 1e-10, 5e-7, 9.9e-7, 1.01e-6, 1e-3, 0.5}) {
    for (double sign : {-1.0, 1.0}) {
      const Quat u = randomQuat(rng);
      const double scale = std::sqrt(1.0 + sign * d);
      const Quat q(scale * u.w(), scale * u.x(), scale * u.y(), scale * u.z());
      const Quat n = normalizedQuaternion(q);
      INFO("|q|^2 - 1 = " << sign * d);
      CHECK(std::abs(n.norm() - 1.0) <= 4 * kEps);
      CHECK((n.coeffs() - u.coeffs()).norm() <= 8 * kEps);
    }
  }
}

TEST_CASE("Eq. 45: composePose equals p_ab + R_ab p_bc and R_ab R_bc", "[model][appendixB]") {
  Rng rng(kSeed + 6);
  for (int k = 0; k < kTrials; ++k) {
    Pose x_ab, x_bc;
    x_ab.p = randomVec3(rng, 3.0);
    x_ab.q = randomQuat(rng);
    x_bc.p = randomVec3(rng, 3.0);
    x_bc.q = randomQuat(rng);
    const Mat3 R_ab = x_ab.q.toRotationMatrix(), R_bc = x_bc.q.toRotationMatrix();
    const Pose x_ac = composePose(x_ab, x_bc);
    CHECK((x_ac.p - (x_ab.p + R_ab * x_bc.p)).norm() <= 16 * kEps * (1.0 + x_ac.p.norm()));
    CHECK((x_ac.q.toRotationMatrix() - R_ab * R_bc).norm() <= 16 * kEps);
  }
}

TEST_CASE(
    "Eq. 46-47: composed twist and acceleration against finite differences, Eq. 47 as "
    "printed fails",
    "[model][appendixB]") {
  Rng rng(kSeed + 7);
  double worst_twist = 0.0, worst_acc = 0.0, smallest_printed = 1e300, largest_printed = 0.0;
  for (int k = 0; k < kTrials; ++k) {
    const SmoothMotion ab = randomSmoothMotion(rng);  // {B} in {A}
    const SmoothMotion bc = randomSmoothMotion(rng);  // {C} in {B}, B components
    const Derivatives fd =
        differentiate([&](double t) { return composePose(ab.at(t), bc.at(t)); }, kStep);
    const Pose x_ab = ab.at(0), x_bc = bc.at(0);
    const Vec6 V = composeTwist(x_ab, ab.twist(), x_bc, bc.twist());
    const Vec6 A = composeAcceleration(x_ab, ab.twist(), ab.acceleration(), x_bc, bc.twist(),
                                       bc.acceleration());
    const Vec6 A_printed = composeAccelerationAsPrinted(x_ab, ab.twist(), ab.acceleration(), x_bc,
                                                        bc.twist(), bc.acceleration());
    CHECK(fdClose(V, fd.twist));
    CHECK(fdClose(A, fd.acceleration));
    worst_twist = std::max(worst_twist, (V - fd.twist).norm() / (1.0 + fd.twist.norm()));
    worst_acc = std::max(worst_acc, (A - fd.acceleration).norm() / (1.0 + fd.acceleration.norm()));
    const double printed = (A_printed - fd.acceleration).norm() / fd.acceleration.norm();
    smallest_printed = std::min(smallest_printed, printed);
    largest_printed = std::max(largest_printed, printed);
    CHECK_FALSE(fdClose(A_printed, fd.acceleration));
    // The print misses exactly w_b x (R_AB ^B v_bc), half the Coriolis acceleration.
    const Vec3 missing = ab.w0.cross(x_ab.q * bc.v0);
    CHECK((A - A_printed).head<3>().isApprox(missing, 1e-12));
    CHECK((A - A_printed).tail<3>().norm() == 0.0);

    const Motion m = composeMotion(ab.motion(), bc.motion());
    CHECK((m.pose.p - composePose(x_ab, x_bc).p).norm() == 0.0);
    CHECK((m.twist - V).norm() == 0.0);
    CHECK((m.acceleration - A).norm() == 0.0);
  }
  std::cout << "[Eq. 46-47] max FD mismatch / (1 + |ref|): twist " << worst_twist
            << ", acceleration " << worst_acc << "; Eq. 47 as printed: relative acceleration "
            << "error in [" << smallest_printed << ", " << largest_printed << "] (" << kTrials
            << " motions)\n";
}

TEST_CASE("Eq. 48-49 (Case I, {B} fixed in {A}): rotateSpatial against finite differences",
          "[model][appendixB]") {
  Rng rng(kSeed + 8);
  for (int k = 0; k < kTrials; ++k) {
    Pose x_ab;
    x_ab.p = randomVec3(rng, 3.0);
    x_ab.q = randomQuat(rng);
    const Mat3 R_ab = RigidTransform(x_ab).rotation();
    const SmoothMotion bc = randomSmoothMotion(rng);
    const Derivatives fd =
        differentiate([&](double t) { return composePose(x_ab, bc.at(t)); }, kStep);
    CHECK(fdClose(rotateSpatial(R_ab, SpatialVelocity(bc.twist())), fd.twist));  // Eq. 48
    CHECK(fdClose(rotateSpatial(R_ab, SpatialAcceleration(bc.acceleration())),
                  fd.acceleration));  // Eq. 49
    // Case I of the general formulas, and the inverse rotation.
    const Vec6 V = composeTwist(x_ab, Vec6::Zero(), bc.at(0), bc.twist());
    CHECK((V - rotateSpatial(R_ab, SpatialVelocity(bc.twist()))).norm() <=
          16 * kEps * (1.0 + V.norm()));
    const Vec6 A = composeAcceleration(x_ab, Vec6::Zero(), Vec6::Zero(), bc.at(0), bc.twist(),
                                       bc.acceleration());
    CHECK((A - rotateSpatial(R_ab, SpatialAcceleration(bc.acceleration()))).norm() <=
          16 * kEps * (1.0 + A.norm()));
    CHECK((unrotateSpatial(R_ab, rotateSpatial(R_ab, SpatialVelocity(bc.twist()))) - bc.twist())
              .norm() <= 16 * kEps * (1.0 + bc.twist().norm()));
    // An untyped 6-vector is rotated the same way.
    CHECK((rotateSpatial(R_ab, bc.twist()) - rotateSpatial(R_ab, SpatialVelocity(bc.twist())))
              .norm() <= 16 * kEps * (1.0 + bc.twist().norm()));
    CHECK((unrotateSpatial(R_ab, bc.twist()) - unrotateSpatial(R_ab, SpatialVelocity(bc.twist())))
              .norm() <= 16 * kEps * (1.0 + bc.twist().norm()));
  }
}

TEST_CASE(
    "Eq. 50-51 (Case II, {C} fixed in {B}): shiftTwist, shiftAcceleration against finite "
    "differences",
    "[model][appendixB]") {
  Rng rng(kSeed + 9);
  for (int k = 0; k < kTrials; ++k) {
    const SmoothMotion ab = randomSmoothMotion(rng);
    Pose x_bc;
    x_bc.p = randomVec3(rng, 3.0);
    x_bc.q = randomQuat(rng);
    const Derivatives fd =
        differentiate([&](double t) { return composePose(ab.at(t), x_bc); }, kStep);
    const Vec3 p_bc = ab.at(0).q * x_bc.p;  // ^A p_bc
    const Vec6 V = shiftTwist(p_bc, ab.twist());
    const Vec6 A = shiftAcceleration(p_bc, ab.twist(), ab.acceleration());
    CHECK(fdClose(V, fd.twist));
    CHECK(fdClose(A, fd.acceleration));
    // Case II of the general formulas.
    CHECK((composeTwist(ab.at(0), ab.twist(), x_bc, Vec6::Zero()) - V).norm() <=
          16 * kEps * (1.0 + V.norm()));
    CHECK((composeAcceleration(ab.at(0), ab.twist(), ab.acceleration(), x_bc, Vec6::Zero(),
                               Vec6::Zero()) -
           A)
              .norm() <= 16 * kEps * (1.0 + A.norm()));
  }
}

TEST_CASE("Eq. 8-10: rigidGraspMotion against finite differences of the grasped EE pose",
          "[model][grasp]") {
  Rng rng(kSeed + 10);
  for (int k = 0; k < kTrials; ++k) {
    const SmoothMotion object = randomSmoothMotion(rng);
    Pose grasp;  // ^O x_i
    grasp.p = randomVec3(rng, 2.0);
    grasp.q = randomQuat(rng);
    // Eq. 8 written out: p_i = p_o + R_WO ^O p_oi, q_i = q_o (x) ^O q_i.
    auto ee_pose = [&](double t) {
      const Pose x_o = object.at(t);
      Pose x;
      x.p = x_o.p + x_o.q.toRotationMatrix() * grasp.p;
      x.q = x_o.q * grasp.q;
      return x;
    };
    const Motion ee = rigidGraspMotion(object.motion(), grasp);
    CHECK((ee.pose.p - ee_pose(0).p).norm() <= 16 * kEps * (1.0 + ee.pose.p.norm()));
    CHECK(rotationDistance(ee.pose.q, ee_pose(0).q) <= 16 * kEps);
    const Derivatives fd = differentiate(ee_pose, kStep);
    CHECK(fdClose(ee.twist, fd.twist));                // Eq. 9
    CHECK(fdClose(ee.acceleration, fd.acceleration));  // Eq. 10
  }
}

TEST_CASE("shiftWrench conserves power: h_c . V_c = h_o . V_o", "[model][spatial]") {
  Rng rng(kSeed + 11);
  for (int k = 0; k < kTrials; ++k) {
    const Vec3 r_oc = randomVec3(rng, 3.0);
    const Vec6 h_c = randomVec6(rng, 10.0), V_o = randomVec6(rng, 2.0);
    const Vec6 V_c = shiftTwist(r_oc, V_o);  // twist of point c (Eq. 50)
    const Vec6 h_o = shiftWrench(r_oc, h_c);
    CHECK(h_o.head<3>() == h_c.head<3>());
    CHECK(std::abs(h_c.dot(V_c) - h_o.dot(V_o)) <=
          64 * kEps * (1.0 + h_c.norm() * V_o.norm() * (1.0 + r_oc.norm())));
  }
}

// The typed spatial quantities: a twist, an acceleration and a wrench are Vec6s with named
// halves, and one kind does not convert to another.
static_assert(std::is_convertible_v<Vec6, SpatialVelocity> &&
                  std::is_convertible_v<Vec6, SpatialAcceleration> &&
                  std::is_convertible_v<Vec6, SpatialForce>,
              "a Vec6 expression converts to every kind");
static_assert(!std::is_constructible_v<SpatialVelocity, SpatialForce> &&
                  !std::is_constructible_v<SpatialForce, SpatialVelocity> &&
                  !std::is_constructible_v<SpatialAcceleration, SpatialVelocity>,
              "one kind does not convert to another");
static_assert(!std::is_assignable_v<SpatialVelocity&, SpatialForce> &&
                  !std::is_assignable_v<SpatialForce&, SpatialAcceleration>,
              "nor is assigned from another");
static_assert(sizeof(SpatialForce) == sizeof(Vec6), "no storage beside the six numbers");
static_assert(
    std::is_same_v<decltype(rotateSpatial(Mat3(), SpatialForce())), SpatialForce> &&
        std::is_same_v<decltype(unrotateSpatial(Mat3(), SpatialVelocity())), SpatialVelocity>,
    "a rotation keeps the kind");
static_assert(std::is_same_v<decltype(rotateSpatial(Mat3(), Vec6())), Vec6> &&
                  std::is_same_v<decltype(unrotateSpatial(Mat3(), Vec6() + Vec6())), Vec6>,
              "an untyped 6-vector stays untyped");

TEST_CASE("SpatialVector: zero by default, [linear; angular] halves, Vec6 arithmetic",
          "[model][spatial]") {
  const SpatialForce zero;
  CHECK(zero == Vec6::Zero());
  const SpatialVelocity V(Vec3(1, 2, 3), Vec3(4, 5, 6));
  CHECK(V == (Vec6() << 1, 2, 3, 4, 5, 6).finished());
  CHECK(V.linear() == Vec3(1, 2, 3));
  CHECK(V.angular() == Vec3(4, 5, 6));
  SpatialVelocity W = V;
  W.angular() *= 2.0;
  W.linear().x() = -1.0;
  CHECK(W == (Vec6() << -1, 2, 3, 8, 10, 12).finished());
  const SpatialVelocity sum = V + 2.0 * W;  // an Eigen expression converts back
  CHECK(sum == (Vec6() << -1, 6, 9, 20, 25, 30).finished());
  // The copy and the copy assignment (written half by half) carry all six numbers.
  const SpatialVelocity copy(W);
  CHECK(copy == W);
  SpatialVelocity assigned;
  assigned = W;
  CHECK(assigned == W);
  const SpatialVelocity& same = assigned;
  assigned = same;  // self-assignment keeps the value
  CHECK(assigned == W);
}

TEST_CASE("RigidTransform holds R(q) and maps points both ways", "[model][spatial]") {
  Rng rng(kSeed + 20);
  for (int k = 0; k < kTrials; ++k) {
    Pose x_ab;
    x_ab.p = randomVec3(rng, 3.0);
    x_ab.q = randomQuat(rng);
    const RigidTransform X_ab(x_ab);
    CHECK(X_ab.rotation() == x_ab.q.toRotationMatrix());
    const Vec3 p_b = randomVec3(rng, 2.0);
    Pose at_p;
    at_p.p = p_b;
    const Vec3 p_a = X_ab * p_b;
    CHECK((p_a - composePose(x_ab, at_p).p).norm() <= 16 * kEps * (1.0 + p_a.norm()));  // Eq. 45
    CHECK((X_ab.inverseTimes(p_a) - p_b).norm() <= 64 * kEps * (1.0 + p_a.norm()));
  }
}

TEST_CASE("ScalarOrMatrix3: s I is scalar, anything else a matrix; the products agree",
          "[model][spatial]") {
  Rng rng(kSeed + 21);
  const Vec3 v = randomVec3(rng, 2.0);
  const ScalarOrMatrix3 scalar(2.5 * Mat3::Identity());
  REQUIRE(scalar.isScalar());
  CHECK(scalar.scalar() == 2.5);
  CHECK(scalar.matrix() == 2.5 * Mat3::Identity());
  CHECK((scalar * v - 2.5 * v).norm() == 0.0);
  CHECK(ScalarOrMatrix3(Mat3::Zero()).isScalar());
  Mat3 diagonal = Vec3(1.0, 2.0, 3.0).asDiagonal();
  Mat3 off_diagonal = 2.0 * Mat3::Identity();
  off_diagonal(1, 2) = off_diagonal(2, 1) = 1e-300;
  for (const Mat3& m : {diagonal, off_diagonal}) {
    const ScalarOrMatrix3 matrix(m);
    CHECK_FALSE(matrix.isScalar());
    CHECK((matrix * v - m * v).norm() == 0.0);
  }
}

TEST_CASE("applyRotatedOperator is T M T^T v with T = diag(R, R)", "[model][spatial]") {
  Rng rng(kSeed + 22);
  for (int k = 0; k < kTrials; ++k) {
    const Mat3 R = randomQuat(rng).toRotationMatrix();
    Mat6 M;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) M(i, j) = randomVec3(rng, 1.0).x();
    Vec6 v;
    v << randomVec3(rng, 1.0), randomVec3(rng, 1.0);
    Mat6 T = Mat6::Zero();
    T.block<3, 3>(0, 0) = R;
    T.block<3, 3>(3, 3) = R;
    const Vec6 expected = T * M * T.transpose() * v;
    CHECK((applyRotatedOperator(R, M, v) - expected).norm() <= 64 * kEps * (1.0 + expected.norm()));
  }
}
