// Hybrid impedance control (Eq. 4) per axis against closed-form second-order responses: the
// law's target acceleration is integrated as an ideal double integrator (the tool follows its
// target acceleration exactly) with a fine RK4 step, and compared with the analytic solution.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "coop/control/hybrid_impedance.hpp"

using namespace coop;
using namespace coop::control;

namespace {

/// RK4 on a single axis j of the tool in {C}: x'' = hic(x, x')[j]; the other axes at rest.
/// h_e_of(x, v) gives the sensed h_e on axis j. Returns x(T) and v(T).
std::pair<double, double> integrateAxis(const HybridImpedanceParameters& p,
                                        const ToolReference& ref, int j, double x0, double v0,
                                        const std::function<double(double, double)>& h_e_of,
                                        double T, double dt = 1e-4) {
  auto acc = [&](double x, double v) {
    Motion tool;
    tool.pose = ref.pose;
    if (j < 3) {
      tool.pose.p[j] = x;
    } else {
      Vec3 axis = Vec3::Zero();
      axis[j - 3] = 1.0;
      tool.pose.q = Quat(Eigen::AngleAxisd(x, axis)) * ref.pose.q;
    }
    tool.twist.setZero();
    tool.twist[j] = v;
    Vec6 h_e = Vec6::Zero();
    h_e[j] = h_e_of(x, v);
    return hybridImpedanceAcceleration(p, tool, h_e, ref)[j];
  };
  double x = x0, v = v0;
  const int steps = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < steps; ++k) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = acc(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = acc(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = acc(x + dt * k3x, v + dt * k3v);
    x += dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  return {x, v};
}

HybridImpedanceParameters paperGains() {
  HybridImpedanceParameters p;
  p.mass << 1, 1, 1, 1, 1, 1;
  p.damping << 0, 8, 0, 40, 40, 40;
  p.stiffness << 0, 16, 0, 400, 400, 400;
  p.force_axis = {{true, false, true, false, false, false}};
  return p;
}

}  // namespace

TEST_CASE("HIC position axis: critically damped step with a constant h_e", "[control][hic]") {
  // M e'' + D e' + K e = -h_e, e(0) = e0, e'(0) = 0, M = 1, D = 8, K = 16 (w = 4, zeta = 1):
  // e(t) = e_inf + (e0 - e_inf) (1 + w t) exp(-w t), e_inf = -h_e / K.
  const HybridImpedanceParameters p = paperGains();
  ToolReference ref;
  ref.pose.p = Vec3(0.3, 0.01, -0.2);
  const double e0 = -0.01, h_e = 0.8, w = 4.0, e_inf = -h_e / 16.0;
  for (double T : {0.25, 0.7, 1.5, 3.0}) {
    const auto [x, v] = integrateAxis(
        p, ref, 1, ref.pose.p.y() + e0, 0.0, [&](double, double) { return h_e; }, T);
    const double expected = e_inf + (e0 - e_inf) * (1.0 + w * T) * std::exp(-w * T);
    const double expected_v = -(e0 - e_inf) * w * w * T * std::exp(-w * T);
    CHECK(x - ref.pose.p.y() == Approx(expected).margin(1e-12));
    CHECK(v == Approx(expected_v).margin(1e-11));
  }
}

TEST_CASE("HIC position axis: underdamped response and the sign of h_e", "[control][hic]") {
  // D = 2, K = 16: w_d = sqrt(16 - 1); e(t) = exp(-t)(e0 cos(w_d t) + e0 / w_d sin(w_d t)).
  HybridImpedanceParameters p = paperGains();
  p.damping[0] = 2.0;
  p.stiffness[0] = 16.0;
  p.force_axis[0] = false;
  ToolReference ref;
  const double e0 = 0.05, wd = std::sqrt(15.0);
  for (double T : {0.3, 1.1, 2.4}) {
    const auto [x, v] = integrateAxis(
        p, ref, 0, e0, 0.0, [](double, double) { return 0.0; }, T);
    (void)v;
    CHECK(
        x ==
        Approx(std::exp(-T) * (e0 * std::cos(wd * T) + e0 / wd * std::sin(wd * T))).margin(1e-12));
  }
  // The tool yields to the wrench acting on it (-h_e): h_e > 0 (tool pushes +x on the
  // environment) ends at e = -h_e / K.
  const auto [x, v] = integrateAxis(
      p, ref, 0, 0.0, 0.0, [](double, double) { return 4.0; }, 20.0);
  (void)v;
  CHECK(x == Approx(-4.0 / 16.0).margin(1e-9));
}

TEST_CASE("HIC force axis: first-order force response against a viscous surface",
          "[control][hic]") {
  // M x'' + D x' = h^d - h_e with h_e = b x' (machining, d_m fixed): v(t) = v_inf (1 -
  // exp(-(b + D) t / M)), v_inf = h^d / (b + D); h_e -> h^d when D = 0. M = 1, b = 200.
  const HybridImpedanceParameters p = paperGains();
  ToolReference ref;
  ref.wrench[2] = -20.0;
  const double b = 200.0;
  for (double T : {0.002, 0.01, 0.05}) {
    const auto [x, v] = integrateAxis(
        p, ref, 2, 0.0, 0.0, [&](double, double vel) { return b * vel; }, T, 1e-6);
    (void)x;
    CHECK(v == Approx(-0.1 * (1.0 - std::exp(-b * T))).margin(1e-12));
  }
  // A force axis ignores K_t and the position reference.
  HybridImpedanceParameters stiff = p;
  stiff.stiffness[2] = 1e6;
  Motion tool;
  tool.pose.p.z() = 5.0;
  const Vec6 h_e = Vec6::Constant(0.5);
  CHECK(hybridImpedanceAcceleration(stiff, tool, h_e, ref)[2] ==
        Approx(hybridImpedanceAcceleration(p, tool, h_e, ref)[2]));
  CHECK(hybridImpedanceAcceleration(p, tool, h_e, ref)[2] == Approx(-20.0 - 0.5));
}

TEST_CASE("HIC rotational axis: critically damped orientation regulation", "[control][hic]") {
  // About a fixed axis e = 2 sin(theta/2) = theta + O(theta^3): for theta0 = 1e-3 rad the
  // response is the linear one, K = 400, D = 40 (w = 20), to O(theta0^3).
  const HybridImpedanceParameters p = paperGains();
  ToolReference ref;
  ref.pose.q = Quat(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  const double th0 = 1e-3, w = 20.0;
  for (int j = 3; j < 6; ++j) {
    for (double T : {0.05, 0.15, 0.4}) {
      const auto [x, v] = integrateAxis(
          p, ref, j, th0, 0.0, [](double, double) { return 0.0; }, T, 1e-5);
      (void)v;
      CHECK(x == Approx(th0 * (1.0 + w * T) * std::exp(-w * T)).margin(1e-10));
    }
  }
}

TEST_CASE("HIC parameters are validated", "[control][hic]") {
  HybridImpedanceParameters p = paperGains();
  CHECK_NOTHROW(validate(p));
  p.mass[4] = 0.0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("hic.mass"));
  p = paperGains();
  p.damping[1] = -1.0;
  CHECK_THROWS_WITH(validate(p), Catch::Contains("hic.damping"));
}
