// A consumer of coop::model for the ABI test (scripts/abi_test.sh): compiled with other
// instruction-set flags than the library, it builds a model, evaluates forward dynamics at a
// few states and prints every result it reads back from CooperativeData (the members whose
// layout would differ), one number per line. The script compares the outputs of all the
// flag combinations.
#include <cstdio>
#include <vector>

#include "coop/model/cooperative.hpp"

using namespace coop;

int main() {
  ObjectParameters object;
  object.mass = 10.0;
  object.inertia = Mat3::Identity() * 8.0;
  object.tool.p = Vec3(-2, 4, 2);
  std::vector<ArmParameters> arms(3);
  const Vec3 grasps[3] = {{1, -1, 1}, {1, 2, 1}, {-2, -1, 1}};
  for (int i = 0; i < 3; ++i) {
    arms[i].name = "arm" + std::to_string(i + 1);
    arms[i].grasp.p = grasps[i];
    arms[i].grasp.q = quatFromRpyDeg(Vec3(30.0 * i, -20.0, 10.0 * i));
    arms[i].mass = 1.2;
    arms[i].inertia = Mat3::Identity() * 1.3 + Mat3::Constant(0.05 * i);
    arms[i].damping = Mat3::Identity() * (12.0 + i);
    arms[i].stiffness = Mat3::Identity() * 2.3;
    arms[i].rot_damping = Mat3::Identity() * 10.0;
    arms[i].rot_stiffness = Mat3::Identity() * 5.0;
  }
  const CooperativeModel model = makeCooperativeModel(object, arms);
  std::vector<CooperativeData> data(2, CooperativeData(model));  // copies: heap blocks moved
  CooperativeInput input(model.numArms());
  for (int k = 0; k < 5; ++k) {
    ObjectState state;
    state.pose.p = Vec3(2.0 + 0.1 * k, -2.0, -2.0 + 0.05 * k);
    state.pose.q = quatFromRpyDeg(Vec3(5.0 * k, -3.0 * k, 7.0 * k));
    state.twist << 0.1, -0.05 * k, 0.02, 0.3, -0.2 * k, 0.5;
    input.desired.pose.p = Vec3(2.0, -2.0, -2.0);
    input.desired.twist << 0.1, 0, 0, 0, 0, 0.1 * k;
    input.desired.acceleration << 0.2, 0, -0.1, 0, 0.1, 0;
    for (int i = 0; i < model.numArms(); ++i)
      input.arm_wrenches[i] << i, 2.0, 32.7, 0.1, 0, -0.1 * i;
    input.tool_wrench << -20, 4, 0, 0, 2, 0;
    CooperativeData& d = data[k % 2];
    forwardDynamics(model, d, state, input);
    const double storage = computeStorageFunction(model, d, state);
    for (int j = 0; j < 36; ++j) std::printf("%.17g\n", d.H(j));
    for (int j = 0; j < 36; ++j) std::printf("%.17g\n", d.C(j));
    for (int j = 0; j < 6; ++j) std::printf("%.17g\n%.17g\n", d.h_g[j], d.acceleration[j]);
    for (const ArmData& arm : d.arms)
      for (int j = 0; j < 6; ++j) std::printf("%.17g\n", arm.grasp_wrench[j]);
    std::printf("%.17g\n", storage);
  }
  return 0;
}
