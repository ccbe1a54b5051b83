// Allocation guard of the controller (its own executable, control_alloc_tests): a control
// step (HIC + frames + inverse dynamics + distribution + coordination), the plants' input
// function and a control period of the reduced plant perform no heap allocation (design §9).
//
// The two counters (operator new and the C allocator, allocation_counter.cpp) are shared with
// alloc/test_model_alloc.cpp. The first test case shows that both counters see a
// deliberate allocation, so the guard cannot pass vacuously.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "allocation_counter.hpp"
#include "coop/control/controller.hpp"
#include "coop/control/environment.hpp"
#include "coop/sim/plant.hpp"
#include "random_system.hpp"

using namespace coop;
using verification::AllocationCount;
using verification::countAllocations;

TEST_CASE("The counters see deliberate allocations", "[control][allocation]") {
  int* volatile p = nullptr;
  const AllocationCount by_new = countAllocations([&] { p = new int(3); });
  delete p;
  CHECK(by_new.cxx == 1);
  const AllocationCount by_eigen = countAllocations([] {
    VecX v = VecX::Zero(64);
    volatile double x = v.sum();
    (void)x;
  });
  CHECK(by_eigen.c >= 1);
  CHECK(countAllocations([] {}).total() == 0);
}

TEST_CASE("A control step performs no heap allocation", "[control][allocation]") {
  verification::Rng rng(1234);
  for (const auto distribution :
       {control::LoadDistribution::MoorePenrose, control::LoadDistribution::Weighted}) {
    const CooperativeModel model = verification::randomModel(rng, 3, false);
    control::ControllerParameters params;
    params.hic.damping << 0, 8, 0, 40, 40, 40;
    params.hic.stiffness << 0, 16, 0, 400, 400, 400;
    params.hic.force_axis = {{true, false, true, false, false, false}};
    params.distribution = distribution;
    params.distribution_weights.assign(3, Mat6::Identity());
    control::CentralizedController controller(model, params);
    control::ToolReference reference;
    reference.wrench[0] = -20.0;
    CooperativeInput input(3);
    const ObjectState state = verification::randomState(rng);
    const Vec6 h_e = verification::randomVec6(rng, 20.0);
    controller.step(0.0, state, h_e, reference);  // the first step starts the target state
    const AllocationCount n = countAllocations([&] {
      for (int k = 1; k <= 100; ++k) {
        controller.step(k * 1e-3, state, h_e, reference);
        controller.fillInput(k * 1e-3 + 5e-4, input);
      }
    });
    CHECK(n.c == 0);
    CHECK(n.cxx == 0);
  }
}

TEST_CASE("The reduced plant integrates control periods without heap allocation",
          "[control][allocation]") {
  verification::Rng rng(4321);
  const CooperativeModel model = verification::randomModel(rng, 3, false);
  sim::ReducedPlant plant(model, sim::ReducedPlantOptions());
  control::PeelingEnvironmentParameters wall;
  wall.force_coefficient = 2e4;
  wall.torque_coefficient = 2e3;
  const Vec6 h_d = verification::randomVec6(rng, 5.0);
  plant.setInputFunction([&](double, const ObjectState& s, CooperativeInput& in) {
    in.desired.pose = s.pose;
    in.desired.twist.setZero();
    for (Vec6& h : in.arm_wrenches) h = h_d;
    Motion object;
    object.pose = s.pose;
    object.twist = s.twist;
    const Motion tool = rigidGraspMotion(object, model.object.tool);
    in.tool_wrench = control::peelingToolWrench(wall, tool.pose, tool.twist);
  });
  plant.initialize(0.0, verification::randomState(rng));
  plant.advanceTo(1e-3);
  const AllocationCount n = countAllocations([&] {
    for (int k = 2; k <= 50; ++k) plant.advanceTo(k * 1e-3);
  });
  CHECK(n.c == 0);
  CHECK(n.cxx == 0);
  CHECK(plant.evaluations() > 49 * 6);  // it did integrate
}
