// Allocation guard (its own executable, model_alloc_tests): one reduced-model evaluation
// performs no heap allocation.
//
// Two counters, so that no allocation path is missed:
//  - the global operator new / new[] (all forms) are replaced by counting versions;
//  - the C allocator (malloc, calloc, realloc, memalign, posix_memalign, aligned_alloc) is
//    interposed and forwarded to glibc's __libc_* entry points. Eigen's dynamic matrices
//    allocate with std::malloc, not with operator new, so this counter is the one that would
//    catch a dynamic-size Eigen temporary.
// The first test case proves that both counters see deliberate allocations, so the guard
// cannot pass vacuously.
#include <atomic>
#include <catch2/catch.hpp>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

#include "coop/model/cooperative.hpp"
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

struct AllocationCount {
  long c = 0;
  long cxx = 0;
};

AllocationCount allocationCount() {
  return {g_c_allocations.load(std::memory_order_relaxed),
          g_new_allocations.load(std::memory_order_relaxed)};
}

AllocationCount since(const AllocationCount& before) {
  const AllocationCount now = allocationCount();
  return {now.c - before.c, now.cxx - before.cxx};
}

void* volatile g_sink = nullptr;  // keeps deliberate allocations from being optimized away

}  // namespace

using namespace coop;
using namespace coop::verification;

TEST_CASE("The allocation counters see deliberate allocations", "[model][alloc]") {
  AllocationCount before = allocationCount();
  int* p = new int(42);
  g_sink = p;
  delete p;
  const AllocationCount by_new = since(before);
  CHECK(by_new.cxx == 1);
  CHECK(by_new.c >= 1);  // the replaced operator new allocates with malloc

  before = allocationCount();
  {
    std::vector<double> v(100, 1.0);
    g_sink = v.data();
  }
  const AllocationCount by_vector = since(before);
  CHECK(by_vector.cxx == 1);

  before = allocationCount();
  {
    Eigen::VectorXd x = Eigen::VectorXd::Ones(100);
    g_sink = x.data();
  }
  const AllocationCount by_eigen = since(before);
  CHECK(by_eigen.c >= 1);  // Eigen allocates with malloc, not with operator new
  CHECK(by_eigen.cxx == 0);

  before = allocationCount();
  void* raw = std::malloc(64);
  g_sink = raw;
  std::free(raw);
  CHECK(since(before).c == 1);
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
    const AllocationCount first_count = since(before);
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
    const AllocationCount many = since(before);
    CHECK(many.c == 0);
    CHECK(many.cxx == 0);
    CHECK(std::isfinite(checksum));
  }
}
