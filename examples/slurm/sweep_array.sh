#!/bin/bash
# A sharded sweep as a Slurm array job: task i of n runs shard i/n into its own file;
# afterwards `snapcap merge` joins the shards (and names any missing case).
#   sbatch --array=1-8 examples/slurm/sweep_array.sh examples/sweeps/paper_findings.toml
#   snapcap merge examples/sweeps/paper_findings.toml --out merged.jsonl shards/shard_*.jsonl
#SBATCH --job-name=snapcap-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=shards/slurm_%A_%a.log
set -euo pipefail
SWEEP=${1:?usage: sbatch --array=1-N sweep_array.sh SWEEP.toml}
N=${SLURM_ARRAY_TASK_COUNT:?run as an array job}
I=${SLURM_ARRAY_TASK_ID:?run as an array job}
mkdir -p shards
# --resume: a requeued or preempted task continues where it stopped.
snapcap sweep "$SWEEP" --out "shards/shard_${I}.jsonl" --shard "${I}/${N}" --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
