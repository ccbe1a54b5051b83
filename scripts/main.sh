#!/usr/bin/env bash
# The main job: installs what is missing, builds in Release, runs every cross-check
# (`coop verify`, report in out/verify/) and the paper's 200 s peeling scenario on the reduced
# plant (`coop simulate`, trajectory, summary and Fig. 7-14 in out/paper/).
# Exit status: that of `coop verify` (0 only when every check passes).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/build.sh"
coop="$root/build/coop"
"$coop" simulate "$root/fixtures/paper_peeling.yaml" --plant reduced --noise off --out "$root/out/paper"
"$coop" verify --out "$root/out/verify"
