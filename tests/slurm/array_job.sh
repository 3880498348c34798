#!/usr/bin/env bash
# GOAL: examples/slurm/sweep_array.sh runs for real as a Slurm array job, and
# `snapcap merge` joins its shards with each case exactly once, also when a task is
# cancelled mid-run and requeued (its --resume finishes the cases it had not written).
#
# Starts a one-node Slurm on this machine (Debian's slurm-wlm 22.05 and munge; as root,
# which the daemons need here): munged as the munge user, then slurmctld and slurmd with a
# configuration written under a temporary directory (SLURM_CONF), the node named by its
# hostname with the CPUs and memory `slurmd -C` reads off it, proctrack/linuxproc and
# task/none (no cgroups needed), no accounting. Everything it starts is stopped at exit.
#
#   bash tests/slurm/array_job.sh [path/to/snapcap]
#
# Needs: root, slurm-wlm and munge (scripts/test.sh installs them). Fails, naming the step,
# when Slurm cannot be started; it never passes without having run the array job.
set -euo pipefail
cd "$(dirname "$0")/../.."
bin=${1:-${CARGO_TARGET_DIR:-$PWD/target}/release/snapcap}
[ -x "$bin" ] || { echo "slurm test: no snapcap binary at $bin (build it first)" >&2; exit 1; }
[ "$(id -u)" = 0 ] || { echo "slurm test: needs root to start slurmctld and slurmd" >&2; exit 1; }
for c in sbatch squeue scontrol slurmctld slurmd munged; do
  command -v "$c" >/dev/null || { echo "slurm test: $c missing (apt-get install slurm-wlm munge)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/snapcap-slurm.XXXXXX)
pids=()
cleanup() {
  set +e
  [ -n "${SLURM_CONF:-}" ] && scancel --quiet --user=root 2>/dev/null
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  [ -f "$work/slurmd.pid" ] && kill "$(cat "$work/slurmd.pid")" 2>/dev/null
  [ -f "$work/slurmctld.pid" ] && kill "$(cat "$work/slurmctld.pid")" 2>/dev/null
  [ -n "${munged_started:-}" ] && pkill -u munge munged 2>/dev/null
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
fail() {
  echo "slurm test FAILED: $*" >&2
  for f in "$work"/*.log "$work"/run/*.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -20 "$f" >&2; }
  done
  exit 1
}

# munge: its key comes with the package; the socket directory must exist and be munge's.
if ! munge -n </dev/null >/dev/null 2>&1; then
  [ -f /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  mkdir -p /run/munge /var/lib/munge /var/log/munge
  chown munge:munge /run/munge /var/lib/munge /var/log/munge
  runuser -u munge -- /usr/sbin/munged || fail "munged did not start"
  munged_started=1
  for _ in $(seq 50); do munge -n </dev/null >/dev/null 2>&1 && break; sleep 0.1; done
  munge -n </dev/null | unmunge >/dev/null || fail "munge cannot encode and decode a credential"
fi

host=$(hostname -s)
node=$(slurmd -C | head -1)
case "$node" in NodeName=*) ;; *) fail "slurmd -C printed no NodeName line: $node" ;; esac
mkdir -p "$work/state" "$work/spool" "$work/run"
cat >"$work/slurm.conf" <<EOF
ClusterName=snapcap-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
SlurmctldPort=16817
SlurmdPort=16818
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobRequeue=1
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
$node State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start"
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -Eq '^(idle|mixed|allocated)' && break
  sleep 0.2
done
sinfo -h -o %T | grep -Eq '^(idle|mixed|allocated)' || fail "the node did not come up: $(sinfo 2>&1)"
echo "slurm test: one-node cluster up ($node)"

# The sweep: 12 caps of about a second each (bulk regions of a thick cap, whose paths run
# long past the fold), two shards.
cat >"$work/run/sweep.toml" <<'EOF'
[cap]
R = 25.0
h = 2.0
theta = 0.8

[active]
config = "bulk"

[sweep]
"active.fraction" = [0.3, 0.325, 0.3375, 0.35, 0.3875, 0.4, 0.4125, 0.4625, 0.475, 0.5, 0.5125, 0.525]
models = ["shell"]
EOF
total=12
cd "$work/run"
export PATH="$(dirname "$bin"):$PATH"
repo=$OLDPWD
job=$(sbatch --parsable --array=1-2 --cpus-per-task=1 --requeue \
  "$repo/examples/slurm/sweep_array.sh" sweep.toml) || fail "sbatch refused the array job"
job=${job%%;*}
echo "slurm test: array job $job submitted"

# Cancel task 1 once it has written a case but not all of its six, and requeue it.
requeued=""
for _ in $(seq 600); do
  lines=$( [ -f shards/shard_1.jsonl ] && wc -l <shards/shard_1.jsonl || echo 0)
  state=$(squeue -h -j "${job}_1" -o %T 2>/dev/null || true)
  if [ "$state" = RUNNING ] && [ "$lines" -ge 1 ] && [ "$lines" -lt 6 ]; then
    scontrol requeue "${job}_1" || fail "scontrol requeue ${job}_1"
    requeued=$lines
    break
  fi
  [ -z "$state" ] && [ "$lines" -ge 6 ] && break
  sleep 0.05
done
[ -n "$requeued" ] || fail "task 1 finished before it could be cancelled mid-run"
echo "slurm test: task ${job}_1 cancelled and requeued after $requeued of its 6 cases"

# A requeued job waits out Slurm's requeue delay (its begin time is set some two minutes
# ahead); let it start as soon as it is pending again.
for _ in $(seq 100); do
  [ "$(squeue -h -j "${job}_1" -o %T 2>/dev/null)" = PENDING ] \
    && scontrol update JobId="${job}_1" StartTime=now 2>/dev/null && break
  sleep 0.1
done
# Wait for every task.
for _ in $(seq 1200); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -j "$job")" ] || fail "the array job did not finish: $(squeue -j "$job")"
for i in 1 2; do
  [ -f "shards/shard_$i.jsonl" ] || fail "shard $i wrote nothing"
done

"$bin" merge sweep.toml --out merged.jsonl shards/shard_1.jsonl shards/shard_2.jsonl \
  || fail "snapcap merge refused the shards"
n=$(wc -l <merged.jsonl)
unique=$(python3 -c 'import json,sys; print(len({json.loads(l)["case_id"] for l in open(sys.argv[1])}))' merged.jsonl)
written=$(cat shards/shard_*.jsonl | wc -l)
[ "$n" = "$total" ] && [ "$unique" = "$total" ] || fail "merged $n records ($unique distinct), expected $total"
[ "$written" = "$total" ] || fail "the shards hold $written lines for $total cases: a case was written twice"
grep -Eq " [1-9][0-9]* already done" slurm-sweep_"${job}"_1.log \
  || fail "the requeued task's log does not show it resuming: $(cat slurm-sweep_"${job}"_1.log)"
echo "slurm test: passed: $total cases, each once, after a requeue mid-run ($(grep -h 'already done' slurm-sweep_"${job}"_1.log | tail -1))"
