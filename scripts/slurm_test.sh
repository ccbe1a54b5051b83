#!/usr/bin/env bash
# The Slurm path of `coop sweep` against a real Slurm: starts a single-node cluster on this
# machine (munged, slurmctld, slurmd; 2 CPUs, a generated slurm.conf for this host), plans a
# 50-run study, submits it as a job array with the collection after it (coop sweep slurm),
# waits, and compares the merged table and every run's summary.json with the same study run
# locally by `coop sweep run --jobs 2` (identical bytes). Needs root and Debian's slurm-wlm and
# munge (scripts/setup.sh installs them).
#   scripts/slurm_test.sh [COOP_BINARY]       exit 0 pass, 1 fail, 77 skipped (not root)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
coop=${1:-$root/build/coop}
coop=$(cd "$(dirname "$coop")" && pwd)/$(basename "$coop")
if [ "$(id -u)" -ne 0 ]; then
  echo "slurm_test: skipped: needs root (starts munged, slurmctld, slurmd)" >&2
  exit 77
fi
for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" >/dev/null || { echo "slurm_test: $tool missing (scripts/setup.sh)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/coop_slurm_test.XXXXXX)
started=()
cleanup() {
  for pid in "${started[@]}"; do kill "$pid" 2>/dev/null || true; done
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT

# munge: reuse a running munged, else start one (its key comes with the Debian package).
if ! munge -n </dev/null >/dev/null 2>&1; then
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  [ -s /etc/munge/munge.key ] || { dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 2>/dev/null;
    chown munge:munge /etc/munge/munge.key; chmod 400 /etc/munge/munge.key; }
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do munge -n </dev/null >/dev/null 2>&1 && break; sleep 0.1; done
  started+=("$(cat /run/munge/munged.pid)")
fi

host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"
export SLURM_CONF=$work/slurm.conf
cat >"$SLURM_CONF" <<CONF
ClusterName=cooptest
SlurmctldHost=$host
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=coop Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$work/slurmctld.pid" ] && break; sleep 0.1; done
started+=("$(cat "$work/slurmctld.pid")")
slurmd -f "$SLURM_CONF"
for _ in $(seq 50); do [ -s "$work/slurmd.pid" ] && break; sleep 0.1; done
started+=("$(cat "$work/slurmd.pid")")
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo -h -o "%P %T %c" | grep -q idle || { echo "slurm_test: the node did not come up" >&2;
  tail -5 "$work/slurmctld.log" "$work/slurmd.log" >&2; exit 1; }

# The study: 50 runs of 2 s (10 noise powers x 5 seeds) on the reduced plant.
mkdir "$work/study"
cp "$root/fixtures/paper_peeling.yaml" "$work/study/paper.yaml"
cat >"$work/study/sweep.yaml" <<'SWEEP'
base: paper.yaml
plant: reduced
duration: 2
metrics: [rms.y_error_m, rms.force_error_x_N, y_regulation.overshoot_percent]
success: [acceptance.checks.y_overshoot.pass]
axes:
  - {key: noise.sensor_power, log_grid: {from: 1.0e-6, to: 0.2, count: 10}}
  - {key: noise.seed, range: {from: 1, to: 5}}
SWEEP
"$coop" sweep plan "$work/study/sweep.yaml" --out "$work/slurm_run" >/dev/null
"$coop" sweep plan "$work/study/sweep.yaml" --out "$work/local_run" >/dev/null
"$coop" sweep slurm "$work/slurm_run" --array-size 4 --partition coop --time 00:10:00 >/dev/null
ids=$(sh "$work/slurm_run/slurm/submit.sh")
collect_id=${ids##* }
echo "slurm_test: submitted array and collection: $ids"
for _ in $(seq 600); do
  [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -o %i)" ] || { echo "slurm_test: jobs still queued after 300 s" >&2; squeue >&2; exit 1; }
[ -s "$work/slurm_run/results.csv" ] || { echo "slurm_test: the collection job wrote no results.csv" >&2;
  cat "$work/slurm_run"/slurm/*.out >&2 || true; tail -20 "$work/slurmctld.log" >&2; exit 1; }

"$coop" sweep run "$work/local_run" --jobs 2 >/dev/null
"$coop" sweep collect "$work/local_run" >/dev/null
status=0
cmp "$work/slurm_run/results.csv" "$work/local_run/results.csv" || status=1
for run in "$work/local_run"/runs/*; do
  cmp "$run/summary.json" "$work/slurm_run/runs/$(basename "$run")/summary.json" || status=1
done
rows=$(($(wc -l <"$work/slurm_run/results.csv") - 1))
[ "$rows" -eq 50 ] || { echo "slurm_test: $rows rows, expected 50" >&2; status=1; }
if [ $status -eq 0 ]; then
  echo "slurm_test: passed: 50 runs as a 4-task Slurm array (collection job $collect_id after it) equal run for run to coop sweep run --jobs 2"
else
  echo "slurm_test: FAILED: the Slurm study differs from the local one" >&2
fi
exit $status
