#!/usr/bin/env bash
# Prior estimation sharded over a real Slurm cluster: a one-node cluster on this machine
# (one_node_cluster.sh), examples/slurm/submit.sh run on a copy of the room_turn workspace with 3 array
# tasks and a dependent merge job, and the merged rotation_priors table compared with a single-process
# run's on another copy. Exit 77 (CTest: skipped) only when the daemons cannot start here.
#   sharded_prior_estimation_test.sh COLMAP_EXTENDED WORKSPACE IMAGES WEIGHTS SCRATCH
set -euo pipefail
[[ $# -eq 5 ]] || { echo "usage: $0 COLMAP_EXTENDED WORKSPACE IMAGES WEIGHTS SCRATCH" >&2; exit 2; }
X=$(realpath "$1") workspace=$(realpath "$2") images=$(realpath "$3") weights=$(realpath "$4") scratch=$5
here=$(cd "$(dirname "$0")" && pwd)
examples=$here/../../examples/slurm
[[ -f $workspace/database.db ]] || { echo "$workspace/database.db: missing (the room_turn fixture runs first)" >&2; exit 1; }
rm -rf "$scratch"
mkdir -p "$scratch"/{single,sharded}
for copy in single sharded; do
  cp "$workspace/database.db" "$scratch/$copy/database.db"
  ln -s "$images" "$scratch/$copy/images"
  ln -s "$workspace/sparse" "$scratch/$copy/sparse"
done

source "$here/one_node_cluster.sh"
trap stop_one_node_cluster EXIT
if ! start_one_node_cluster "$scratch/cluster"; then
  for tool in munged slurmctld slurmd sbatch; do
    command -v "$tool" >/dev/null || { echo "FAIL: $tool is not installed (scripts/install_deps.sh installs it)" >&2; exit 1; }
  done
  echo "SKIPPED: the Slurm daemons could not start on this machine (logs: $scratch/cluster/log)" >&2
  tail -n 5 "$scratch"/cluster/log/*.log >&2 || true
  exit 77
fi

OMP_NUM_THREADS=1 "$X" rotation_prior_estimator --database_path "$scratch/single/database.db" \
  --image_path "$scratch/single/images" --input_path "$scratch/single/sparse" --weights "$weights" \
  --PriorEstimation.num_threads 1 >"$scratch/single.log"
if ! SBATCH_WAIT=1 COLMAPX_BINARY=$X COLMAPX_THREADS=1 timeout 300 bash "$examples/submit.sh" "$scratch/sharded" 3 \
     --weights "$weights"; then
  echo "FAIL: the merge job did not succeed within 300 s" >&2
  squeue --all --format="%i %j %T %r" >&2 || true
  tail -n 20 "$scratch"/sharded/prior_shards/*.log >&2 || true
  exit 1
fi
ls -d "$scratch"/sharded/prior_shards/shard-*
grep -h "Wrote\|Imported" "$scratch"/sharded/prior_shards/*.log

/usr/bin/python3 - "$scratch/single/database.db" "$scratch/sharded/database.db" <<'PY'
import math, sqlite3, sys
def table(path):
    rows = sqlite3.connect(path).execute("SELECT pair_id, qw, qx, qy, qz, sigma, source FROM rotation_priors")
    return {r[0]: r[1:] for r in rows}
single, sharded = table(sys.argv[1]), table(sys.argv[2])
# Float32 inference is not bit-reproducible from run to run: with the same inputs one pair's estimate has
# differed by 0.0017 deg between two runs of this test, and its sigma moves with it. A merge that mixed up
# pairs or shards would be off by degrees.
MAX_ANGLE_DEG, MAX_SIGMA_CHANGE = 0.01, 0.01
assert len(single) >= 5, f"the single-process run wrote only {len(single)} priors"
assert single.keys() == sharded.keys(), f"pairs differ: {sorted(single.keys() ^ sharded.keys())}"
for pair, a in single.items():
    b = sharded[pair]
    dot = abs(sum(x * y for x, y in zip(a[:4], b[:4])))
    angle = 2 * math.degrees(math.acos(min(1.0, dot)))
    assert angle < MAX_ANGLE_DEG, f"pair {pair}: the merged prior is {angle} deg from the single run's"
    assert abs(a[4] - b[4]) <= MAX_SIGMA_CHANGE * a[4], f"pair {pair}: sigma {b[4]} vs {a[4]}"
    assert a[5] == b[5], f"pair {pair}: source {b[5]} vs {a[5]}"
print(f"PASS: {len(single)} priors from 3 Slurm array tasks and one merge job equal the single-process run's")
PY
