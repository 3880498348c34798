#!/bin/bash
# A sharded sweep as a Slurm array job: task i of n runs shard i/n into its own file;
# afterwards `snapcap merge` joins the shards (and names any missing case). A task that
# is cancelled and requeued (scontrol requeue, preemption) continues its shard: --resume.
# Each task's log is slurm-sweep_<job>_<task>.log in the submit directory (Slurm opens it
# before the script runs, so it cannot go into a directory the script makes).
#   sbatch --array=1-8 examples/slurm/sweep_array.sh examples/sweeps/paper_findings.toml
#   (tested for real: tests/slurm/array_job.sh, a one-node Slurm started by the test)
#   snapcap merge examples/sweeps/paper_findings.toml --out merged.jsonl shards/shard_*.jsonl
#SBATCH --job-name=snapcap-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=slurm-sweep_%A_%a.log
set -euo pipefail
SWEEP=${1:?usage: sbatch --array=1-N sweep_array.sh SWEEP.toml}
N=${SLURM_ARRAY_TASK_COUNT:?run as an array job}
I=${SLURM_ARRAY_TASK_ID:?run as an array job}
mkdir -p shards
# --resume: a requeued or preempted task continues where it stopped.
snapcap sweep "$SWEEP" --out "shards/shard_${I}.jsonl" --shard "${I}/${N}" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
