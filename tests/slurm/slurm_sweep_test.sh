#!/usr/bin/env bash
# `mops sweep --backend slurm` for real: starts a single-node Slurm cluster of its own (slurmctld
# and slurmd as root, auth/none, proctrack/linuxproc, task/none, jobcomp/filetxt, private ports and
# state in a temporary folder), submits tests/slurm/sweep.yaml, waits, checks the runs, the
# afterany report and a resubmission, and stops the cluster by PID (scancel first: stopping slurmd
# does not stop its jobs).
#
#   tests/slurm/slurm_sweep_test.sh <path to mops>
# Exit 77 (skipped) without root or Slurm, unless MOPS_REQUIRE_SLURM=1 (as .ci/run sets).
set -uo pipefail
mops="$(realpath "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

skip() {
  echo "SKIP: $*" >&2
  if [ "${MOPS_REQUIRE_SLURM:-0}" = 1 ]; then echo "MOPS_REQUIRE_SLURM=1: failing instead" >&2; exit 1; fi
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root"
for b in slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$b" >/dev/null || skip "$b not found (Debian packages slurmctld slurmd slurm-client)"
done

work="$(mktemp -d /tmp/mops-slurm.XXXXXX)"
host="$(hostname -s)"
port=$((20000 + ($$ % 20000)))
export SLURM_CONF="$work/slurm.conf"
mkdir -p "$work/state" "$work/spool"
cat > "$SLURM_CONF" <<CONF
ClusterName=mopstest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/none
CredType=cred/none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/filetxt
JobCompLoc=$work/jobcomp.txt
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=mops Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

stop_pid() {  # stop a daemon by its pid file and wait until it is gone
  local file="$1" pid
  [ -f "$file" ] || return 0
  pid="$(cat "$file")"
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null
}
cleanup() {
  scancel --full --quiet --user=root 2>/dev/null
  for _ in $(seq 50); do [ -z "$(squeue --noheader 2>/dev/null)" ] && break; sleep 0.1; done
  stop_pid "$work/slurmd.pid"
  stop_pid "$work/slurmctld.pid"
  if [ "${status:-1}" -ne 0 ]; then
    echo "--- slurmctld.log (tail)"; tail -n 20 "$work/slurmctld.log" 2>/dev/null
    echo "--- slurmd.log (tail)"; tail -n 20 "$work/slurmd.log" 2>/dev/null
  fi
  rm -rf "$work"
}
trap cleanup EXIT

fail() { echo "FAIL: $*" >&2; status=1; exit 1; }

slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  sinfo --noheader --format=%T 2>/dev/null | grep -q idle && break
  sleep 0.2
done
sinfo --noheader --format=%T | grep -q idle || fail "the node did not become idle: $(sinfo 2>&1)"

out="$work/sweep"
"$mops" sweep "$here/sweep.yaml" --backend slurm --throttle 2 --cpus-per-task 1 --wait --out "$out" \
  > "$work/submit.out" 2> "$work/submit.err"
rc=$?
cat "$work/submit.err" >&2
[ "$rc" -eq 1 ] || fail "mops sweep exited $rc, expected 1 (two runs fail by design)"
grep -q -- '--array=0-3%2' "$out/slurm/array.sbatch" || fail "array.sbatch lacks --array=0-3%2: $(cat "$out/slurm/array.sbatch")"
grep -q -- '--cpus-per-task=1' "$out/slurm/array.sbatch" || fail "array.sbatch lacks --cpus-per-task=1"
for i in 0 1; do
  [ -f "$out/run_$i/result.json" ] || fail "run_$i has no result.json: $(cat "$out/run_$i.log" 2>&1)"
  grep -q '"status": "completed"' "$out/run_$i/run.json" || fail "run_$i is not completed"
done
for i in 2 3; do
  grep -q "start 5 is past the last reply" "$out/run_$i.log" || fail "run_$i.log does not say why it failed"
done
# The aggregate step ran after every task, failed ones included (afterany), and listed the failures.
for _ in $(seq 50); do [ -f "$out/report.md" ] && break; sleep 0.1; done
[ -f "$out/report.md" ] || fail "no report.md: the afterany report job did not run ($(cat "$out/report.log" 2>&1))"
grep -q "Missing or failed runs (2)" "$out/report.md" || fail "report.md does not list the 2 failed runs"
grep -q "run_2 (llm.options.start=5,seed=1): failed" "$out/report.md" || fail "report.md does not name run_2"
[ "$(grep -c 'ArrayTaskId=' "$work/jobcomp.txt")" -eq 4 ] || fail "jobcomp does not record 4 array tasks"
grep -q 'Name=mops-sweep-report JobState=' "$work/jobcomp.txt" || fail "jobcomp has no report job"

# Resubmitting runs only what is not completed.
before="$(stat -c %Y "$out/run_0/result.json")"
"$mops" sweep "$here/sweep.yaml" --backend slurm --wait --out "$out" > /dev/null 2> "$work/resubmit.err"
grep -q "2 runs already completed; 2 to run" "$work/resubmit.err" || fail "resubmission: $(cat "$work/resubmit.err")"
grep -q -- '--array=2-3$' "$out/slurm/array.sbatch" || fail "resubmitted array is not 2-3"
[ "$(stat -c %Y "$out/run_0/result.json")" = "$before" ] || fail "a completed run was run again"
[ "$(grep -c '"array_job"' "$out/slurm/jobs.json")" -eq 2 ] || fail "jobs.json does not record both submissions"
echo "slurm sweep: ok"
status=0
