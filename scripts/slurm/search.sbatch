#!/bin/bash
# One shard of a search per array task; each writes its own folder.
#   sbatch --array=0-9 scripts/slurm/search.sbatch SCENARIO SHARDS [nepso run options]
# The shard count is the array's size; task i writes SHARDS-i. --resume makes
# a requeued task go on from its checkpoints. `nepso` must be on the PATH.
#SBATCH --job-name=nepso-search
#SBATCH --array=0-9
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --requeue
set -euo pipefail
scenario=$1 shards=$2
shift 2
srun nepso run "$scenario" \
    --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" \
    --threads "${SLURM_CPUS_PER_TASK}" \
    --out "${shards}-${SLURM_ARRAY_TASK_ID}" --resume --quiet "$@"
