#!/usr/bin/env bash
# The shared-library install test (CTest `install_shared`; docs/install.md, "Shared
# libraries"): configures a separate build of the library layers and the `coop` executable with
# BUILD_SHARED_LIBS=ON (no tests, no Python module, no benchmarks) in BUILD_DIR/install-shared,
# builds the `coop` target only (it links every layer), and runs scripts/install_test.sh on it
# with --shared: install into a temporary prefix, move the prefix, check the shared libraries
# and their RUNPATH, build examples/ against the installed package (CMake and pkg-config), run
# them and the installed coop and compare their numbers with `coop eval`.
#   scripts/install_shared_test.sh BUILD_DIR NATIVE CXX_COMPILER
# NATIVE: the parent build's COOP_NATIVE; CXX_COMPILER: its C++ compiler. The build directory
# is kept, so a second run only rebuilds what changed (and ccache, when the parent build found
# it, serves the objects of another tree with the same flags).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$1/install-shared
native=$2
compiler=$3
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER="$(command -v ccache)"); fi
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_SHARED_LIBS=ON \
  -DCOOP_BUILD_TESTS=OFF -DCOOP_BUILD_PYTHON=OFF -DCOOP_BUILD_BENCHMARKS=OFF \
  -DCOOP_NATIVE="$native" -DCMAKE_CXX_COMPILER="$compiler" "${launcher[@]}" >"$build.log" 2>&1 ||
  { cat "$build.log" >&2; echo "install_shared: configure failed" >&2; exit 1; }
cmake --build "$build" --target coop -j2 >>"$build.log" 2>&1 ||
  { tail -n 40 "$build.log" >&2; echo "install_shared: build failed" >&2; exit 1; }
bash "$root/scripts/install_test.sh" "$build" --shared
