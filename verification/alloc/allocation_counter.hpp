// Heap-allocation counters for the allocation guards (see allocation_counter.cpp: it replaces
// the global operator new and interposes the C allocator, so only the guard executables link it).
#pragma once

namespace coop::verification {

/// Allocations counted so far: through the C allocator (malloc family; the replaced operator
/// new allocates with malloc too, so a `new` counts in both) and through operator new.
struct AllocationCount {
  long c = 0;
  long cxx = 0;
  long total() const { return c + cxx; }
};

AllocationCount allocationCount();
AllocationCount allocationsSince(const AllocationCount& before);

/// Allocations made while f runs.
template <class F>
AllocationCount countAllocations(F&& f) {
  const AllocationCount before = allocationCount();
  f();
  return allocationsSince(before);
}

}  // namespace coop::verification
