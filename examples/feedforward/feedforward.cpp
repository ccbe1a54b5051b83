// Feed-forward control of the object with coop's reduced model (Eq. 13): along a desired object
// trajectory, the wrench the arms must apply so that the object follows it exactly, distributed
// to the grasps by Eq. 23, and the grasp wrenches h_i that result (Eq. 38).
//   feedforward SCENARIO          the trajectory; exit 1 if the object would not follow it
//   feedforward SCENARIO STATE    H, C, h_g and h_i at a `coop eval` state file, as JSON
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "coop/io/eval_state.hpp"
#include "coop/io/scenario.hpp"
#include "coop/model/cooperative.hpp"

using namespace coop;

void printJson(const CooperativeData& data);  // below: H, C, h_g, grasp_wrenches

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) return std::fprintf(stderr, "usage: feedforward SCENARIO [STATE]\n"), 2;
  const io::Scenario scenario = io::loadScenario(argv[1]);  // throws io::InputError
  const CooperativeModel& model = scenario.model;
  CooperativeData data(model);
  if (argc == 3) {
    const io::EvalState at = io::loadState(argv[2], model);
    forwardDynamics(model, data, at.object, at.input);
    printJson(data);
    return 0;
  }
  CooperativeInput input(model.numArms());
  Motion& d = input.desired;  // x_o^d(t): 0.1 m sway along x and 0.2 rad about z at 0.5 Hz
  VecX h(6 * model.numArms());
  std::vector<Vec3> p_oi(model.numArms());
  double worst = 0.0;
  for (int k = 0; k <= 2000; ++k) {  // 2 s at 1 kHz
    const double t = 1e-3 * k, w = M_PI, s = std::sin(w * t), c = std::cos(w * t);
    d.pose.p = Vec3(2 + 0.1 * s, -2, -2);
    d.pose.q = Quat(Eigen::AngleAxisd(0.2 * s, Vec3::UnitZ()));
    d.twist << 0.1 * w * c, 0, 0, 0, 0, 0.2 * w * c;
    d.acceleration << -0.1 * w * w * s, 0, 0, 0, 0, -0.2 * w * w * s;
    const ObjectState state{d.pose, d.twist};  // the object on the trajectory
    for (Vec6& h_i : input.arm_wrenches) h_i.setZero();
    computeReducedModel(model, data, state, input);  // H, C, D, K, h_g, ... at this state
    // Eq. 13 with xdd_o = xdd_o^d, solved for the arms' share h_o^d = G h^d (Eq. 20):
    const Vec6 h_o = data.H * d.acceleration + (data.C + data.D) * d.twist + data.h_g +
                     data.K * data.pose_error - data.h_xd + data.h_r + data.tool_wrench_on_com;
    for (int i = 0; i < model.numArms(); ++i) p_oi[i] = data.arms[i].p_oi;
    applyGraspPseudoInverse(p_oi, h_o, h);  // Eq. 23: h^d = G^+ h_o
    for (int i = 0; i < model.numArms(); ++i) input.arm_wrenches[i] = h.segment<6>(6 * i);
    forwardDynamics(model, data, state, input);  // xdd_o and the grasp wrenches h_i (Eq. 38)
    worst = std::max(worst, (data.acceleration - d.acceleration).norm());
  }
  std::printf("feedforward: %d arms, worst |xdd_o - xdd_o^d| = %.3g\n", model.numArms(), worst);
  return worst <= 1e-9 ? 0 : 1;
}

void printVector(const char* name, const Vec6& v, const char* end = ",\n") {
  std::printf("\"%s\": [", name);
  for (int j = 0; j < 6; ++j) std::printf("%.17g%s", v[j], j < 5 ? ", " : "]");
  std::printf("%s", end);
}

void printJson(const CooperativeData& data) {
  std::printf("{\n");
  for (const auto& [name, m] : {std::pair<const char*, const Mat6&>{"H", data.H}, {"C", data.C}})
    for (int r = 0; r < 6; ++r)
      printVector((name + std::to_string(r)).c_str(), m.row(r).transpose());
  for (std::size_t i = 0; i < data.arms.size(); ++i)
    printVector(("grasp_wrench" + std::to_string(i)).c_str(), data.arms[i].grasp_wrench);
  printVector("h_g", data.h_g, "\n}\n");
}
