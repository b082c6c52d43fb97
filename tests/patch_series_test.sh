#!/usr/bin/env bash
# colmap_patches/series applies to COLMAP 3.8's pristine Debian source, applying it again changes nothing,
# and a tree it does not fit stops the build with the patch's name.
#   patch_series_test.sh SCRATCH_DIR
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
scratch=${1:?scratch folder}
source_dir=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/source/colmap-3.8
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$scratch" && mkdir -p "$scratch"
cp -a "$source_dir/src" "$scratch/src"

out=$(bash "$repo/scripts/apply_patch_series.sh" "$scratch" 2>&1) || fail "series does not apply: $out"
[[ $out == *"applied: 0001-command-registry.patch"* ]] || fail "0001 not applied: $out"
grep -q 'void RegisterCommand' "$scratch/src/exe/colmap.h" || fail "0001 left no RegisterCommand"
grep -q 'void Database::CreateRotationPriorsTable' "$scratch/src/base/database.cc" || fail "0002 left no table"
grep -q 'void Database::OpenReadOnly' "$scratch/src/base/database.cc" || fail "0004 left no read-only opening"

cp -a "$scratch/src" "$scratch/once"
out=$(bash "$repo/scripts/apply_patch_series.sh" "$scratch" 2>&1) || fail "second application failed: $out"
[[ $(grep -c 'already applied' <<<"$out") -eq $(grep -c -v -E '^\s*(#|$)' "$repo/colmap_patches/series") ]] ||
  fail "second application did not skip every patch: $out"
diff -r "$scratch/once" "$scratch/src" >/dev/null || fail "second application changed the tree"

rm -rf "$scratch/src" && cp -a "$source_dir/src" "$scratch/src"
sed -i 's/^int main(int argc, char\*\* argv) {$/int main(int argc, char** argv) {  \/\/ edited/' "$scratch/src/exe/colmap.cc"
if out=$(bash "$repo/scripts/apply_patch_series.sh" "$scratch" 2>&1); then
  fail "a patch applied to a tree it does not fit"
fi
[[ $out == *"patch 0001-command-registry.patch does not apply"* ]] || fail "error does not name the patch: $out"
echo "patch series: applies, is idempotent, fails loudly on a mismatching tree"
