#!/usr/bin/env bash
# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer, in its own build
# directory (build-asan/, -O1 so it stays fast enough; ccache when found, like every build).
# Any finding fails: UBSan does not recover (-fno-sanitize-recover, halt_on_error), ASan aborts,
# leaks are reported at exit. Usage: scripts/sanitize.sh [extra ctest args]
# Excluded, because they cannot run under ASan (COOP_SANITIZE_EXCLUDE, a ctest -E regex):
#  - the Python module (not built): Debian's python3 is not linked with the ASan runtime;
#  - model_alloc_tests, control_alloc_tests: they replace malloc and operator new with
#    counting versions, and ASan must own the allocator;
#  - install_examples, abi_layout: they build consumer programs against the installed
#    libraries without -fsanitize, which cannot link the instrumented objects;
#  - ratio_guard: a timing ratio calibrated on the optimized build.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$root/build-asan"
bash "$root/scripts/setup.sh"
flags="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCOOP_BUILD_BENCHMARKS=OFF -DCOOP_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Also excluded: the tests that build or time other binaries (the install and ABI consumers,
# the Doxygen run, the timing ratio), which are not coop code under test.
exclude=${COOP_SANITIZE_EXCLUDE-"alloc_tests|install_examples|install_shared|abi_layout|api_docs|ratio_guard"}
start=$(date +%s)
cd "$build"
status=0
ctest --output-on-failure -j"$(nproc)" ${exclude:+-E "$exclude"} "$@" || status=$?
echo "coop sanitize: ctest took $(($(date +%s) - start)) s" >&2
exit "$status"
