#!/usr/bin/env bash
# The ABI test (CTest `abi_layout`; docs/install.md, "ABI"): consumers compiled with other
# instruction-set flags than coop::model must work or fail to build, never corrupt memory.
#   scripts/abi_test.sh LIBRARY NATIVE DEFINITIONS
# LIBRARY: the built coop_model (static or shared), NATIVE: ON when it was built with
# -march=native, DEFINITIONS: coop::model's PUBLIC Eigen layout definitions (comma-separated).
# Builds the other variant of the library from model/src (-march=x86-64 if LIBRARY is native,
# and the reverse), then the consumer verification/abi/abi_consumer.cpp with -march=native and
# with -march=x86-64 against both libraries, runs all four and requires identical numbers (to
# 1e-12 relative: the instruction sets round differently). Finally a consumer compiled without
# the definitions, with a layout other than the library's, must fail to link on the layout
# guard (coop/model/abi.hpp).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
library=$1
native=$2
IFS=',' read -r -a definitions <<<"$3"
defs=()
for d in "${definitions[@]}"; do defs+=("-D$d"); done
cxx=(${CXX:-c++})
if command -v ccache >/dev/null; then cxx=(ccache "${cxx[@]}"); fi
read -r -a eigen_flags <<<"$(pkg-config --cflags eigen3)"
common=(-std=c++17 -O2 -DNDEBUG -I"$root/model/include" "${eigen_flags[@]}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

case "$native" in
  ON | on | 1 | TRUE | true) lib_native=$library; lib_portable=$work/libportable.a; other=x86-64 ;;
  *) lib_portable=$library; lib_native=$work/libnative.a; other=native ;;
esac
objects=()
for src in "$root"/model/src/*.cpp; do
  obj=$work/$(basename "$src" .cpp).o
  "${cxx[@]}" "${common[@]}" "${defs[@]}" -march=$other -c "$src" -o "$obj"
  objects+=("$obj")
done
if [ "$other" = native ]; then ar rcs "$lib_native" "${objects[@]}"; else ar rcs "$lib_portable" "${objects[@]}"; fi

for march in native x86-64; do
  "${cxx[@]}" "${common[@]}" "${defs[@]}" -march=$march -c "$root/verification/abi/abi_consumer.cpp" \
    -o "$work/consumer_$march.o"
  for lib in native portable; do
    libfile=lib_$lib
    exe=$work/consumer_${march}_lib_$lib
    "${cxx[@]}" "$work/consumer_$march.o" "${!libfile}" -Wl,-rpath,"$(dirname "${!libfile}")" -o "$exe"
    "$exe" >"$exe.out" || { echo "abi_test: consumer -march=$march against the $lib library failed (exit $?)" >&2; exit 1; }
    echo "abi_test: consumer -march=$march, library $lib: $(wc -l <"$exe.out") numbers"
  done
done
reference=$work/consumer_native_lib_native.out
for out in "$work"/consumer_*.out; do
  paste "$reference" "$out" | awk -v f="$(basename "$out")" '
    { d = $1 - $2; if (d < 0) d = -d; s = ($1 < 0 ? -$1 : $1); if (d > 1e-12 * (1 + s)) { bad++; if (bad < 4) print "abi_test: " f " line " NR ": " $1 " vs " $2 > "/dev/stderr" } }
    END { if (NR == 0) { print "abi_test: no output" > "/dev/stderr"; exit 1 } exit bad > 0 }' ||
    { echo "abi_test: $(basename "$out") differs from the native build's numbers" >&2; exit 1; }
done

# Without the definitions, -march=x86-64 gives Eigen's SSE layout (16-byte alignment): it must
# not link against a library whose layout is another one.
"${cxx[@]}" "${common[@]}" -march=x86-64 -c "$root/verification/abi/abi_consumer.cpp" -o "$work/bare.o"
if "${cxx[@]}" "$work/bare.o" "$lib_native" -o "$work/bare" 2>"$work/bare.err"; then
  echo "abi_test: a consumer without the layout definitions linked against the library" >&2
  exit 1
fi
grep -q 'coop::abi::eigen_layout_16_16' "$work/bare.err" || {
  echo "abi_test: the mismatched consumer failed to link, but not on the layout guard:" >&2
  cat "$work/bare.err" >&2
  exit 1
}
echo "abi_test: a consumer without the definitions fails to link: $(grep -o 'undefined reference to .coop::abi::[a-z_0-9]*()' "$work/bare.err" | head -1)"
