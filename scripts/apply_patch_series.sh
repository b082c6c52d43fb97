#!/usr/bin/env bash
# Applies colmap_patches/series to a COLMAP source tree. Idempotent: an already applied patch is skipped;
# a patch that neither applies nor is applied stops with an error naming it.
#   scripts/apply_patch_series.sh TREE [PATCH_DIR]
set -euo pipefail
tree=${1:?usage: apply_patch_series.sh TREE [PATCH_DIR]}
patch_dir=${2:-$(cd "$(dirname "$0")/../colmap_patches" && pwd)}
[[ -f $patch_dir/series ]] || { echo "apply_patch_series.sh: missing $patch_dir/series" >&2; exit 1; }

while read -r name; do
  [[ -z $name || $name == \#* ]] && continue
  file=$patch_dir/$name
  [[ -f $file ]] || { echo "apply_patch_series.sh: series names $name, which is not in $patch_dir" >&2; exit 1; }
  if patch -d "$tree" -p1 --dry-run --reverse --force --silent <"$file" >/dev/null 2>&1; then
    echo "[patches] already applied: $name" >&2
  elif patch -d "$tree" -p1 --dry-run --forward --silent <"$file" >/dev/null 2>&1; then
    patch -d "$tree" -p1 --forward --silent <"$file"
    echo "[patches] applied: $name" >&2
  else
    patch -d "$tree" -p1 --dry-run --forward <"$file" >&2 || true
    echo "apply_patch_series.sh: patch $name does not apply to $tree" >&2
    exit 1
  fi
done <"$patch_dir/series"
