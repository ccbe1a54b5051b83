// The allocation counters of the allocation guards (model_alloc_tests, control_alloc_tests):
// linked into each guard executable, never into anything else.
//
// Two counters, so that no allocation path is missed:
//  - the global operator new / new[] (all forms) are replaced by counting versions;
//  - the C allocator (malloc, calloc, realloc, memalign, posix_memalign, aligned_alloc) is
//    interposed and forwarded to glibc's __libc_* entry points (so this is Linux/glibc only).
//    Eigen's dynamic matrices allocate with std::malloc, not with operator new, so this counter
//    is the one that would catch a dynamic-size Eigen temporary.
#include "allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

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

namespace coop::verification {

AllocationCount allocationCount() {
  return {g_c_allocations.load(std::memory_order_relaxed),
          g_new_allocations.load(std::memory_order_relaxed)};
}

AllocationCount allocationsSince(const AllocationCount& before) {
  const AllocationCount now = allocationCount();
  return {now.c - before.c, now.cxx - before.cxx};
}

}  // namespace coop::verification
