// A user's control loop: coop's centralized controller (Eq. 22-26) stepped at 1 kHz against the
// reduced model (Eq. 13) as the plant, which the user integrates (10 second-order Taylor steps
// per control period). The paper's gains; the tool, at rest on the surface {C}, is commanded
// 1 cm along {C}'s y (a position axis: critically damped, K_t = 16, D_t = 8) with no contact.
//   control_loop SCENARIO    exit 1 unless (a) at every step the plant's acceleration under the
//   controller's inputs is the controller's target xdd_o^t (the library's own test tolerance)
//   and (b) the tool's y follows e'' + 8 e' + 16 e = 0 to 2 % of the step (its settling band).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "coop/control/controller.hpp"
#include "coop/io/scenario.hpp"
#include "coop/model/cooperative.hpp"

using namespace coop;

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: control_loop SCENARIO\n"), 2;
  const CooperativeModel model = io::loadScenario(argv[1]).model;
  control::ControllerParameters parameters;
  parameters.rate = 1000.0;
  parameters.hic.damping << 0, 8, 0, 40, 40, 40;
  parameters.hic.stiffness << 0, 16, 0, 400, 400, 400;
  parameters.hic.force_axis = {true, false, true, false, false, false};
  parameters.constraint_frame.p = Vec3(0, 2, 0);  // {C} in {W}
  control::CentralizedController controller(model, parameters);
  control::ToolReference reference;  // ^C x_t^d; h_t^d = 0 on the force axes
  const double depth = 0.01;
  reference.pose.p = Vec3(0, depth, 0);

  ObjectState state;  // the tool (^O p_t = (-2, 4, 2)) at {C}'s origin, at rest
  state.pose.p = Vec3(2, -2, -2);
  CooperativeData data(model);
  CooperativeInput input(model.numArms());
  const Vec6 h_e = Vec6::Zero();  // no contact
  const double T = controller.period(), dt = T / 10;
  double worst_id = 0.0, worst_path = 0.0, step_seconds = 0.0;
  const int steps = 3000;  // 3 s
  for (int k = 0; k < steps; ++k) {
    const double t = k * T;
    const auto start = std::chrono::steady_clock::now();
    const control::ControllerOutput& out = controller.step(t, state, h_e, reference);
    step_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    controller.fillInput(t, input);
    const Vec6& xdd_t = out.object_acceleration_target;
    worst_id = std::max(worst_id, (forwardAcceleration(model, data, state, input) - xdd_t).norm() /
                                      (1.0 + xdd_t.norm()));
    const double y_t = (state.pose.p + state.pose.q * model.object.tool.p).y() - 2.0;
    const double e = -depth * (1 + 4 * t) * std::exp(-4 * t);  // y_t - depth, analytic
    worst_path = std::max(worst_path, std::abs(y_t - depth - e));
    for (int j = 0; j < 10; ++j) {  // the plant over [t, t + T): exact for a constant xdd_o
      controller.fillInput(t + j * dt, input);
      const Vec6 a = forwardAcceleration(model, data, state, input);
      state.pose.p += dt * state.twist.head<3>() + 0.5 * dt * dt * a.head<3>();
      state.pose.q =
          integrateQuaternion(state.pose.q, state.twist.tail<3>() + 0.5 * dt * a.tail<3>(), dt);
      state.twist += dt * a;
    }
  }
  std::printf(
      "control_loop: %d steps at %.0f Hz, %.0f ns per controller step; worst xdd_o - "
      "xdd_o^t: %.3g (relative), worst tool path error: %.3g m\n",
      steps, parameters.rate, 1e9 * step_seconds / steps, worst_id, worst_path);
  return worst_id <= 1e-9 && worst_path <= 0.02 * depth ? 0 : 1;
}
