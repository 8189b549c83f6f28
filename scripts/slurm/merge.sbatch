#!/bin/bash
# Join the shards of scripts/slurm/search.sbatch into the files one whole run
# writes (run it after every array task ended: --dependency=afterok:JOB).
#   sbatch --dependency=afterok:JOB scripts/slurm/merge.sbatch OUT SHARDS [nepso merge options]
#SBATCH --job-name=nepso-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail
out=$1 shards=$2
shift 2
srun nepso merge "$out" "${shards}"-* --quiet "$@"
