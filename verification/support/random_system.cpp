#include "random_system.hpp"

namespace coop::verification {

double uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vec3 randomVec3(Rng& rng, double half_width) {
  return Vec3(uniform(rng, -half_width, half_width), uniform(rng, -half_width, half_width),
              uniform(rng, -half_width, half_width));
}

Vec6 randomVec6(Rng& rng, double half_width) {
  Vec6 v;
  v << randomVec3(rng, half_width), randomVec3(rng, half_width);
  return v;
}

Quat randomQuat(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

Mat3 randomSpd(Rng& rng, double lo, double hi) {
  const Mat3 R = randomQuat(rng).toRotationMatrix();
  const Vec3 eig(uniform(rng, lo, hi), uniform(rng, lo, hi), uniform(rng, lo, hi));
  const Mat3 m = R * eig.asDiagonal() * R.transpose();
  return 0.5 * (m + m.transpose());
}

CooperativeModel randomModel(Rng& rng, int num_arms, bool anisotropic) {
  auto matrix = [&](double lo, double hi) -> Mat3 {
    return anisotropic ? randomSpd(rng, lo, hi) : Mat3(uniform(rng, lo, hi) * Mat3::Identity());
  };
  ObjectParameters object;
  object.mass = uniform(rng, 2.0, 20.0);
  object.inertia = matrix(0.5, 10.0);
  object.tool.p = randomVec3(rng, 3.0);
  object.tool.q = randomQuat(rng);
  std::vector<ArmParameters> arms(num_arms);
  for (int i = 0; i < num_arms; ++i) {
    ArmParameters& a = arms[i];
    a.name = "arm" + std::to_string(i + 1);
    a.grasp.p = randomVec3(rng, 2.0);
    a.grasp.q = randomQuat(rng);
    a.mass = uniform(rng, 0.5, 3.0);
    a.inertia = matrix(0.3, 3.0);
    a.damping = matrix(1.0, 30.0);
    a.stiffness = matrix(0.5, 50.0);
    a.rot_damping = matrix(1.0, 20.0);
    a.rot_stiffness = matrix(0.5, 20.0);
  }
  return makeCooperativeModel(object, arms);
}

ObjectState randomState(Rng& rng) {
  ObjectState s;
  s.pose.p = randomVec3(rng, 3.0);
  s.pose.q = randomQuat(rng);
  s.twist = randomVec6(rng, 2.0);
  return s;
}

CooperativeInput randomInput(Rng& rng, const ObjectState& state, int num_arms) {
  CooperativeInput in(num_arms);
  in.desired.pose.p = state.pose.p + randomVec3(rng, 0.3);
  const Vec3 axis_angle = randomVec3(rng, 0.3);
  in.desired.pose.q =
      (Quat(Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized())) * state.pose.q)
          .normalized();
  in.desired.twist = randomVec6(rng, 1.0);
  in.desired.acceleration = randomVec6(rng, 2.0);
  for (int i = 0; i < num_arms; ++i) {
    in.arm_wrenches[i] = randomVec6(rng, 20.0);
    in.arm_disturbances[i] = randomVec6(rng, 2.0);
  }
  in.tool_wrench = randomVec6(rng, 20.0);
  in.object_disturbance = randomVec6(rng, 5.0);
  return in;
}

}  // namespace coop::verification
