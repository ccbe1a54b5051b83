// Allocation guard (its own executable, model_alloc_tests): one reduced-model evaluation
// performs no heap allocation.
//
// The two counters (operator new and the C allocator) are in allocation_counter.cpp.
// The first test case proves that both counters see deliberate allocations, so the guard
// cannot pass vacuously.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "allocation_counter.hpp"
#include "coop/model/cooperative.hpp"
#include "random_system.hpp"

namespace {

void* volatile g_sink = nullptr;  // keeps deliberate allocations from being optimized away

}  // namespace

using namespace coop;
using namespace coop::verification;

TEST_CASE("The allocation counters see deliberate allocations", "[model][alloc]") {
  AllocationCount before = allocationCount();
  int* p = new int(42);
  g_sink = p;
  delete p;
  const AllocationCount by_new = allocationsSince(before);
  CHECK(by_new.cxx == 1);
  CHECK(by_new.c >= 1);  // the replaced operator new allocates with malloc

  before = allocationCount();
  {
    std::vector<double> v(100, 1.0);
    g_sink = v.data();
  }
  const AllocationCount by_vector = allocationsSince(before);
  CHECK(by_vector.cxx == 1);

  before = allocationCount();
  {
    Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
    g_sink = x.data();
  }
  const AllocationCount by_eigen = allocationsSince(before);
  CHECK(by_eigen.c >= 1);  // Eigen allocates with malloc, not with operator new
  CHECK(by_eigen.cxx == 0);

  before = allocationCount();
  void* raw = std::malloc(64);
  g_sink = raw;
  std::free(raw);
  CHECK(allocationsSince(before).c == 1);
}

TEST_CASE("One forwardDynamics evaluation for N = 3 performs no heap allocation",
          "[model][alloc]") {
  Rng rng(31337);
  for (bool anisotropic : {false, true}) {
    const CooperativeModel model = randomModel(rng, 3, anisotropic);
    CooperativeData data(model);  // preallocated
    std::vector<ObjectState> states;
    std::vector<CooperativeInput> inputs;
    for (int k = 0; k < 50; ++k) {
      states.push_back(randomState(rng));
      inputs.push_back(randomInput(rng, states.back(), 3));
    }
    INFO("anisotropic = " << anisotropic);

    // The very first evaluation on fresh data: no warm-up.
    AllocationCount before = allocationCount();
    const Vec6 first = forwardDynamics(model, data, states[0], inputs[0]);
    const AllocationCount first_count = allocationsSince(before);
    CHECK(first_count.c == 0);
    CHECK(first_count.cxx == 0);
    CHECK(first.allFinite());
    CHECK(first.norm() > 0.0);

    // Many evaluations, and the other algorithms of the model.
    double checksum = 0.0;
    before = allocationCount();
    for (int k = 0; k < 50; ++k) {
      checksum += forwardDynamics(model, data, states[k], inputs[k]).sum();
      computeCoriolisMatrixAsPrinted(model, data, states[k]);
      checksum += computeStorageFunction(model, data, states[k]);
      checksum += data.C_as_printed.sum() + data.arms[2].grasp_wrench.sum();
    }
    const AllocationCount many = allocationsSince(before);
    CHECK(many.c == 0);
    CHECK(many.cxx == 0);
    CHECK(std::isfinite(checksum));

    // The lean evaluation an integrator calls, on fresh data.
    CooperativeData lean(model);
    before = allocationCount();
    for (int k = 0; k < 50; ++k)
      checksum += forwardAcceleration(model, lean, states[k], inputs[k]).sum() +
                  forwardAccelerationMatrixFree(model, lean, states[k], inputs[k]).sum();
    const AllocationCount lean_count = allocationsSince(before);
    CHECK(lean_count.c == 0);
    CHECK(lean_count.cxx == 0);
    CHECK(std::isfinite(checksum));
  }
}
