// Allocation guard of the controller (its own executable, control_alloc_tests): a control
// step (HIC + frames + inverse dynamics + distribution + coordination), the plants' input
// function and a control period of the reduced plant perform no heap allocation (DESIGN §9).
//
// Two counters, as in alloc/test_model_alloc.cpp (same interposition): the global operator new
// family is replaced, and the C allocator is interposed (Eigen's dynamic matrices allocate with
// std::malloc, not with operator new). The first test case shows that both counters see a
// deliberate allocation, so the guard cannot pass vacuously.
#include <atomic>
#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

#include "coop/control/controller.hpp"
#include "coop/control/environment.hpp"
#include "coop/sim/plant.hpp"
#include "random_system.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}

namespace {
std::atomic<long> g_c_allocations{0};    // malloc family
std::atomic<long> g_new_allocations{0};  // operator new family

void countC() {
  g_c_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// ---- the C allocator, interposed -------------------------------------------------------
extern "C" {
void* malloc(std::size_t size) noexcept {
  countC();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  countC();
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) noexcept {
  countC();
  return __libc_realloc(ptr, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countC();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countC();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  countC();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* ptr) noexcept {
  __libc_free(ptr);
}
}

// ---- the global operator new, replaced ------------------------------------------------
namespace {
void* countedNew(std::size_t size) {
  g_new_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* countedAlignedNew(std::size_t size, std::align_val_t alignment) {
  g_new_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(alignment);
  void* p = std::aligned_alloc(a, ((size == 0 ? 1 : size) + a - 1) / a * a);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) {
  return countedNew(size);
}
void* operator new[](std::size_t size) {
  return countedNew(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedNew(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return countedNew(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t a) {
  return countedAlignedNew(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return countedAlignedNew(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace {

struct Allocations {
  long c = 0;
  long op_new = 0;
  long total() const { return c + op_new; }
};

/// Heap allocations (both counters) made while f runs.
template <class F>
Allocations countAllocations(F&& f) {
  const long c0 = g_c_allocations.load(), n0 = g_new_allocations.load();
  f();
  return {g_c_allocations.load() - c0, g_new_allocations.load() - n0};
}

}  // namespace

using namespace coop;

TEST_CASE("The counters see deliberate allocations", "[control][allocation]") {
  int* volatile p = nullptr;
  const Allocations by_new = countAllocations([&] { p = new int(3); });
  delete p;
  CHECK(by_new.op_new == 1);
  const Allocations by_eigen = countAllocations([] {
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
    const Allocations n = countAllocations([&] {
      for (int k = 1; k <= 100; ++k) {
        controller.step(k * 1e-3, state, h_e, reference);
        controller.fillInput(k * 1e-3 + 5e-4, input);
      }
    });
    CHECK(n.c == 0);
    CHECK(n.op_new == 0);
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
  const Allocations n = countAllocations([&] {
    for (int k = 2; k <= 50; ++k) plant.advanceTo(k * 1e-3);
  });
  CHECK(n.c == 0);
  CHECK(n.op_new == 0);
  CHECK(plant.evaluations() > 49 * 6);  // it did integrate
}
