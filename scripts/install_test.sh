#!/usr/bin/env bash
# The install test (CTest `install_examples`, and `install_shared` through
# scripts/install_shared_test.sh; docs/install.md): installs a built tree into a temporary
# prefix and moves the prefix elsewhere (an installed tree is relocatable), checks what was
# installed, builds examples/ out of tree against it with find_package(coop) and runs them,
# compares their numbers with the installed `coop eval`, and builds example (a) once more with
# pkg-config instead of CMake.
#   scripts/install_test.sh BUILD_DIR [--shared]
# --shared: the tree was built with BUILD_SHARED_LIBS=ON; also checks that every layer is a
# shared library, that the installed coop and libraries find each other through a relative
# RPATH ($ORIGIN/../lib) and load coop's libraries from the prefix only.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$1" && pwd)
shared=${2:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
fail() { echo "install_test: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/staged" >/dev/null
mv "$work/staged" "$prefix"  # nothing may refer to the prefix it was installed to
data=$prefix/share/coop/fixtures
scenario=$data/paper_peeling.yaml
state=$data/states/paper_moving.yaml
for f in bin/coop lib/cmake/coop/coopConfig.cmake lib/cmake/coop/coopConfigVersion.cmake \
  lib/pkgconfig/coop-model.pc lib/pkgconfig/coop-io.pc include/coop/model/cooperative.hpp \
  include/coop/io/scenario.hpp share/coop/fixtures/golden/manifest.json; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
# Private headers stay private: no src/ header, none of verification/support.
for private in closed_chain_system.hpp random_system.hpp newton_euler.hpp check_util.hpp; do
  if find "$prefix/include" -name "$private" | grep -q .; then fail "private header installed: $private"; fi
done
if grep -rqE '#include "(random_system|newton_euler|reference_systems|closed_chain_system)' "$prefix/include"; then
  fail "an installed header includes a private one"
fi

if [ "$shared" = --shared ]; then
  for layer in model control io reference sim study verification; do
    [ -e "$prefix/lib/libcoop_$layer.so" ] || fail "not installed: lib/libcoop_$layer.so"
    [ ! -e "$prefix/lib/libcoop_$layer.a" ] || fail "a static lib/libcoop_$layer.a in a shared build"
  done
  for elf in "$prefix/bin/coop" "$prefix"/lib/libcoop_*.so; do
    runpath=$(readelf -d "$elf" | sed -n 's/.*(\(RUNPATH\|RPATH\)).*\[\(.*\)\]/\2/p')
    [ "$runpath" = '$ORIGIN/../lib' ] || fail "$(basename "$elf"): RUNPATH '$runpath', not \$ORIGIN/../lib"
  done
  # Every coop library the installed coop loads comes from the prefix (not the build tree).
  loaded=0
  while read -r name _ path _; do
    [ "$(dirname "$(realpath "$path")")" = "$(realpath "$prefix/lib")" ] ||
      fail "bin/coop loads $name from outside the prefix: $path"
    loaded=$((loaded + 1))
  done < <(ldd "$prefix/bin/coop" | grep 'libcoop_')
  [ "$loaded" -ge 7 ] || fail "bin/coop loads $loaded coop libraries, not the seven layers"
  echo "install_test: shared libraries, RUNPATH \$ORIGIN/../lib, coop loads them from the prefix"
fi

# A component brings its own dependencies only; a version outside 0.3 is refused.
mkdir -p "$work/components"
cat >"$work/components/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(components LANGUAGES CXX)
find_package(coop 0.3 CONFIG REQUIRED COMPONENTS model)
if(NOT TARGET coop::model OR TARGET coop::io OR TARGET coop::control OR TARGET coop::sim
   OR DEFINED yaml-cpp_DIR OR DEFINED Simbody_DIR OR DEFINED Boost_DIR)
  message(FATAL_ERROR "COMPONENTS model loaded more than coop::model and Eigen3")
endif()
find_package(coop 0.3 CONFIG REQUIRED COMPONENTS io)
if(NOT TARGET coop::io OR TARGET coop::reference OR DEFINED Simbody_DIR)
  message(FATAL_ERROR "COMPONENTS io loaded more than model, io and yaml-cpp")
endif()
find_package(coop 0.4 CONFIG QUIET)
if(coop_FOUND)
  message(FATAL_ERROR "coop 0.4 was accepted")
endif()
find_package(coop 0.3 CONFIG REQUIRED COMPONENTS verification)
CMAKE
cmake -S "$work/components" -B "$work/components/build" -DCMAKE_PREFIX_PATH="$prefix" \
  >"$work/components.log" 2>&1 || { cat "$work/components.log" >&2; fail "component check failed"; }

# The examples, out of tree, with find_package(coop) (consumer flags: the compiler's default
# -march, whatever the library was built with).
cmake -S "$root/examples" -B "$work/examples" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >"$work/examples.log" 2>&1 ||
  { cat "$work/examples.log" >&2; fail "examples: configure failed"; }
cmake --build "$work/examples" -j"$(nproc)" >>"$work/examples.log" 2>&1 ||
  { cat "$work/examples.log" >&2; fail "examples: build failed"; }

"$work/examples/feedforward" "$scenario" || fail "feedforward along the trajectory failed"
"$work/examples/control_loop" "$scenario" || fail "control_loop failed"

# Example (a)'s numbers at a state against the installed `coop eval`.
"$prefix/bin/coop" eval "$scenario" --state "$state" >"$work/eval.json"
"$work/examples/feedforward" "$scenario" "$state" >"$work/feedforward.json"
compare_with_eval() {
  /usr/bin/python3 - "$work/eval.json" "$1" <<'PY'
import json, sys
reduced = json.load(open(sys.argv[1]))["reduced"]
mine = json.load(open(sys.argv[2]))
expected = {"h_g": reduced["h_g"]}
for r in range(6):
    expected[f"H{r}"] = reduced["H"][r]
    expected[f"C{r}"] = reduced["C"][r]
for i, h in enumerate(reduced["grasp_wrenches"]):
    expected[f"grasp_wrench{i}"] = h
if set(expected) != set(mine):
    sys.exit(f"install_test: keys differ: {sorted(set(expected) ^ set(mine))}")
for key, values in expected.items():
    for a, b in zip(values, mine[key]):
        if abs(a - b) > 1e-12 * (1 + abs(a)):
            sys.exit(f"install_test: {key}: coop eval {a!r}, example {b!r}")
print(f"install_test: {sys.argv[2].split('/')[-1]}: {len(expected)} rows equal to coop eval's")
PY
}
compare_with_eval "$work/feedforward.json" || fail "feedforward differs from coop eval"

# The same example with pkg-config instead of CMake, and another -march than CMake's default.
read -r -a pc_flags <<<"$(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs coop-io)"
"${CXX:-c++}" -std=c++17 -O2 -march=x86-64 "$root/examples/feedforward/feedforward.cpp" "${pc_flags[@]}" \
  -Wl,-rpath,"$prefix/lib" -o "$work/feedforward_pc" || fail "pkg-config build failed"
"$work/feedforward_pc" "$scenario" "$state" >"$work/feedforward_pc.json"
compare_with_eval "$work/feedforward_pc.json" || fail "the pkg-config build differs from coop eval"
# The installed coop is relocatable: from another directory, with no COOP_DATA_DIR, it finds its
# built-in scenarios and goldens in <prefix>/share/coop (the build tree is not on its search
# path), verifies (the closed-loop and golden checks load them) and checks the goldens.
mkdir -p "$work/elsewhere"
(
  cd "$work/elsewhere"
  unset COOP_DATA_DIR
  "$prefix/bin/coop" verify --quick --quiet --only closed_loop_plants --only golden_regression \
    --out "$work/elsewhere/verify" >"$work/verify.log" 2>&1 ||
    fail "the installed coop verify failed: $(tail -n 3 "$work/verify.log")"
  "$prefix/bin/coop" golden check "$data/golden" >"$work/golden.log" 2>&1 ||
    fail "the installed coop golden check failed: $(tail -n 3 "$work/golden.log")"
)
grep -q "paper_reference_20s" "$work/golden.log" || fail "golden check did not compare the paper case"
echo "install_test: the installed coop verifies and checks its goldens from another directory"
echo "install_test: passed"
