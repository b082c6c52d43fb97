#!/usr/bin/env bash
# Rotation priors for a workspace over SHARDS Slurm array tasks, then one dependent job that merges the
# shards into the database (afterok: the merge runs only when every shard succeeded; otherwise it is
# cancelled and the database is unchanged).
#   examples/slurm/submit.sh WORKSPACE SHARDS [EXTRA OPTIONS for rotation_prior_estimator...]
# Prints the two job ids. With SBATCH_WAIT=1 it waits for the merge and exits with its status.
set -euo pipefail
[[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || { echo "usage: $0 WORKSPACE SHARDS [OPTIONS...]" >&2; exit 2; }
workspace=$(cd "$1" && pwd); shards=$2; shift 2
here=$(cd "$(dirname "$0")" && pwd)
X=${COLMAPX_BINARY:-colmap-extended}
[[ -f $workspace/database.db ]] || { echo "$workspace/database.db: no such database" >&2; exit 1; }
mkdir -p "$workspace/prior_shards"
array=$(sbatch --parsable --array="0-$((shards - 1))" --output="$workspace/prior_shards/job-%A_%a.log" \
        --export=ALL,COLMAPX_BINARY="$X" "$here/estimate_priors.sbatch" "$workspace" "$shards" "$@")
wait_flag=()
[[ ${SBATCH_WAIT:-0} == 1 ]] && wait_flag=(--wait)
merge=$(sbatch --parsable "${wait_flag[@]}" --dependency="afterok:${array%%;*}" --kill-on-invalid-dep=yes --job-name=colmapx-merge \
        --output="$workspace/prior_shards/merge-%j.log" \
        --wrap="'$X' rotation_prior_importer --database_path '$workspace/database.db' --input_path '$workspace/prior_shards'")
echo "shards: job $array; merge: job $merge"
