#include "finite_differences.hpp"

namespace coop::verification {

ObjectState movedAlongTwist(const ObjectState& s0, double t) {
  ObjectState s = s0;
  s.pose.p = s0.pose.p + t * s0.twist.head<3>();
  s.pose.q = integrateQuaternion(s0.pose.q, s0.twist.tail<3>(), t);
  return s;
}

Mat6 inertiaRate(const CooperativeModel& model, const ObjectState& state,
                 const CooperativeInput& input, double h) {
  CooperativeData d(model);
  auto H_at = [&](double t) -> Mat6 {
    computeArmKinematics(model, d, movedAlongTwist(state, t), input);
    computeInertiaMatrix(model, d);
    return d.H;
  };
  return (H_at(-2 * h) - 8.0 * H_at(-h) + 8.0 * H_at(h) - H_at(2 * h)) / (12.0 * h);
}

}  // namespace coop::verification
