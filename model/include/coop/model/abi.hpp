// Link-time guard of the Eigen layout the library was built with.
//
// The size and alignment of every fixed-size Eigen member of coop's types (CooperativeData,
// ObjectState, ...) follow EIGEN_MAX_STATIC_ALIGN_BYTES, and Eigen's heap allocator follows
// EIGEN_DEFAULT_ALIGN_BYTES; without an explicit definition both follow the instruction set
// (-march). coop::model pins both with PUBLIC compile definitions (model/CMakeLists.txt, the
// pkg-config file coop-model.pc), so a consumer gets the library's layout whatever its -march.
// A consumer that includes these headers without those definitions and ends up with another
// layout does not link: every translation unit that includes coop/model/spatial.hpp calls
// coop::abi::eigen_layout_<static alignment>_<heap alignment>() during static initialization,
// and the library defines that function for its own layout only. Building against a mismatched
// library therefore fails with "undefined reference to coop::abi::eigen_layout_S_H()" instead of
// corrupting memory at run time.
#pragma once

#include <Eigen/Core>

/// @cond COOP_INTERNAL
#define COOP_ABI_LAYOUT_NAME_(s, h) eigen_layout_##s##_##h
#define COOP_ABI_LAYOUT_NAME(s, h) COOP_ABI_LAYOUT_NAME_(s, h)
/// The guard function's name for the current translation unit's Eigen layout.
#define COOP_ABI_LAYOUT \
  COOP_ABI_LAYOUT_NAME(EIGEN_MAX_STATIC_ALIGN_BYTES, EIGEN_DEFAULT_ALIGN_BYTES)
/// @endcond

namespace coop::abi {

/// Defined by the library for the layout it was compiled with; returns its static alignment.
int COOP_ABI_LAYOUT();

/// Makes every translation unit that includes this header reference the guard (the call cannot
/// be optimized out: the function is defined in another translation unit).
inline const int layout_guard = COOP_ABI_LAYOUT();

}  // namespace coop::abi
