#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, and runs coop on the paper's case:
# `coop eval` of the reduced model and the Simbody reference at a moving state, then (when the
# simulation layer is built) `coop simulate` of the 200 s peeling scenario into out/paper/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
coop="$root/build/coop"
"$coop" eval "$root/fixtures/paper_peeling.yaml" --state "$root/fixtures/states/paper_moving.yaml"
if "$coop" simulate --help >/dev/null 2>&1; then
  "$coop" simulate "$root/fixtures/paper_peeling.yaml" --plant reduced --out "$root/out/paper"
  echo "coop: wrote $root/out/paper (trajectory.csv, summary.json, fig07..fig14 SVG)" >&2
fi
