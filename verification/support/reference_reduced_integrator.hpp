// A small, tight, test-local integrator of the reduced model (Eq. 13) for the trajectory
// comparisons with the reference: classical RK4 with a fixed step on y = [p; q; v; w] (13),
// q = [w, x, y, z] with qdot = 1/2 [0; w] (x) q (world angular velocity), the quaternion
// renormalized after every step. Steps are fitted exactly into each advanceTo interval, so a
// zero-order-held input that changes between advanceTo calls is integrated exactly as held.
// Not the simulation layer's integrator (sim/ has its own); verification only.
#pragma once

#include <cmath>
#include <stdexcept>

#include "coop/model/cooperative.hpp"

namespace coop::verification {

class ReducedRk4 {
 public:
  using Vec13 = Eigen::Matrix<double, 13, 1>;

  ReducedRk4(const CooperativeModel& model, InputFunction inputs, double max_step)
      : model_(model),
        data_(model),
        inputs_(std::move(inputs)),
        input_(model.numArms()),
        max_step_(max_step) {}

  void initialize(double t0, const ObjectState& x0) {
    t_ = t0;
    y_ = pack(x0);
  }

  /// Integrates to t with equal RK4 steps of at most max_step.
  void advanceTo(double t) {
    if (t < t_) throw std::invalid_argument("ReducedRk4::advanceTo: time going backwards");
    if (t == t_) return;
    const long n = static_cast<long>(std::ceil((t - t_) / max_step_ - 1e-9));
    const double h = (t - t_) / static_cast<double>(n);
    const double t0 = t_;
    for (long k = 0; k < n; ++k) step(t0 + k * h, h);
    t_ = t;
  }

  double time() const { return t_; }
  ObjectState state() const { return unpack(y_); }
  /// Object acceleration at the current state (inputs from the input function).
  Vec6 acceleration() {
    const ObjectState x = unpack(y_);
    inputs_(t_, x, input_);
    return forwardDynamics(model_, data_, x, input_);
  }

 private:
  static Vec13 pack(const ObjectState& x) {
    Vec13 y;
    y << x.pose.p, x.pose.q.w(), x.pose.q.x(), x.pose.q.y(), x.pose.q.z(), x.twist;
    return y;
  }
  static ObjectState unpack(const Vec13& y) {
    ObjectState x;
    x.pose.p = y.head<3>();
    x.pose.q = Quat(y[3], y[4], y[5], y[6]).normalized();
    x.twist = y.tail<6>();
    return x;
  }

  Vec13 derivative(double t, const Vec13& y) {
    const ObjectState x = unpack(y);
    inputs_(t, x, input_);
    const Vec6& acc = forwardDynamics(model_, data_, x, input_);
    const Vec3 w = y.segment<3>(10);
    const Quat q(y[3], y[4], y[5], y[6]);  // unnormalized inside a step, as integrated
    const Quat qdot = Quat(0.0, w.x(), w.y(), w.z()) * q;
    Vec13 dy;
    dy << y.segment<3>(7), 0.5 * qdot.w(), 0.5 * qdot.x(), 0.5 * qdot.y(), 0.5 * qdot.z(), acc;
    return dy;
  }

  void step(double t, double h) {
    const Vec13 k1 = derivative(t, y_);
    const Vec13 k2 = derivative(t + 0.5 * h, y_ + 0.5 * h * k1);
    const Vec13 k3 = derivative(t + 0.5 * h, y_ + 0.5 * h * k2);
    const Vec13 k4 = derivative(t + h, y_ + h * k3);
    y_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    y_.segment<4>(3).normalize();
  }

  const CooperativeModel& model_;
  CooperativeData data_;
  InputFunction inputs_;
  CooperativeInput input_;
  double max_step_;
  double t_ = 0.0;
  Vec13 y_ = Vec13::Zero();
};

}  // namespace coop::verification
