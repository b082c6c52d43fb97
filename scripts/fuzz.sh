#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang (ASan + UBSan) into build-fuzz/ and runs each for
# SECONDS (default 600) on one core, from a seed corpus written by the project's own writers and the inputs
# that once failed (tests/fuzz/regressions/TARGET/). Prints a table of targets, seconds, executions and
# crashes; crashing inputs are kept in build-fuzz/crashes/TARGET/.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
seconds=${1:-600}
shift || true
repo=$(cd "$(dirname "$0")/.." && pwd)
build=$repo/build-fuzz
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang++ (Debian clang; scripts/install_deps.sh)" >&2; exit 1; }
cmake -S "$repo/tests/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build"
"$build/fuzz_seed_writer" "$build/seeds"
mkdir -p "$build/seeds/fuzz_weights_sidecar"
find "$repo/model/weights" -name '*.pt.json' -exec cp {} "$build/seeds/fuzz_weights_sidecar/" \;
targets=("$@")
if [[ ${#targets[@]} -eq 0 ]]; then
  mapfile -t targets < <(cd "$build" && find . -maxdepth 1 -type f -executable -name 'fuzz_*' ! -name fuzz_seed_writer \
                           -printf '%f\n' | sort)
fi
printf '| target | seconds | executions | crashes |\n|---|---:|---:|---:|\n' >"$build/results.md"
status=0
for target in "${targets[@]}"; do
  corpus=$build/corpus/$target crashes=$build/crashes/$target
  mkdir -p "$corpus" "$crashes"
  cp -n "$build/seeds/$target/"* "$corpus/" 2>/dev/null || true
  cp -n "$repo/tests/fuzz/regressions/$target/"* "$corpus/" 2>/dev/null || true  # inputs that once failed
  log=$build/$target.log
  if (cd "$crashes" && "$build/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$corpus" >"$log" 2>&1); then :; else status=1; fi
  runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
  found=$(find "$crashes" -type f | wc -l)
  printf '| %s | %s | %s | %s |\n' "$target" "$seconds" "$runs" "$found" | tee -a "$build/results.md"
done
echo "results: $build/results.md"
exit $status
