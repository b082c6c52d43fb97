#!/usr/bin/env bash
# One shard of rotation_prior_estimator per array task, the task id being the shard index:
#   sbatch --array=0-$((SHARDS - 1)) examples/slurm/estimate_priors.sbatch WORKSPACE SHARDS [EXTRA OPTIONS...]
# WORKSPACE holds database.db, images/ and sparse/ (the mapper's models); each task writes its shard
# folder under WORKSPACE/prior_shards and leaves the database alone. A failed task is re-run alone
# (`sbatch --array=3 ... WORKSPACE SHARDS`) and replaces its shard. When every task has ended, merge in one transaction (examples/slurm/submit.sh does both):
#   colmap-extended rotation_prior_importer --database_path WORKSPACE/database.db --input_path WORKSPACE/prior_shards
# EXTRA OPTIONS go to rotation_prior_estimator (--weights, --pairs_path ...). COLMAPX_BINARY names the
# binary if colmap-extended is not on PATH; COLMAPX_THREADS the LibTorch threads (default: the task's CPUs).
#SBATCH --job-name=colmapx-priors
#SBATCH --cpus-per-task=2
#SBATCH --ntasks=1
set -euo pipefail
[[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ && -n ${SLURM_ARRAY_TASK_ID:-} ]] || {
  echo "usage: sbatch --array=0-LAST estimate_priors.sbatch WORKSPACE SHARDS [OPTIONS...]" >&2; exit 2; }
workspace=$1 shards=$2; shift 2
# One LibTorch thread per allocated core, and no OpenMP spinning between batches.
export OMP_WAIT_POLICY=passive
exec "${COLMAPX_BINARY:-colmap-extended}" rotation_prior_estimator \
  --database_path "$workspace/database.db" --image_path "$workspace/images" --input_path "$workspace/sparse" \
  --PriorEstimation.num_shards "$shards" --PriorEstimation.shard_index "$SLURM_ARRAY_TASK_ID" \
  --PriorEstimation.num_threads "${COLMAPX_THREADS:-${SLURM_CPUS_PER_TASK:-1}}" \
  --PriorEstimation.output_path "$workspace/prior_shards" "$@"
