#!/usr/bin/env bash
# Builds COLMAP 3.8 from Debian's source package with the patch series in colmap_patches/ applied, once per
# machine: the build is cached outside the clone, keyed by source version + patch-series hash + build
# options, so CI and later sessions reuse it. Prints the install prefix as its last line.
#
#   scripts/build_colmap.sh [--print-key]
#
# Environment: COLMAP_EXTENDED_CACHE (default /var/cache/colmap-extended), COLMAP_BUILD_JOBS (default nproc).
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
cache=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}
source_dir=$cache/source/colmap-3.8
patch_dir=$repo/colmap_patches
jobs=${COLMAP_BUILD_JOBS:-$(nproc)}

readonly CMAKE_OPTIONS=(
  -DCMAKE_BUILD_TYPE=Release -DGUI_ENABLED=OFF -DOPENGL_ENABLED=OFF -DCUDA_ENABLED=OFF
  -DCGAL_ENABLED=OFF -DIPO_ENABLED=OFF -DTESTS_ENABLED=OFF -DBOOST_STATIC=OFF -DCCACHE_ENABLED=ON
)

fail() { echo "build_colmap.sh: $*" >&2; exit 1; }

[[ -f $source_dir/.colmap-extended-version ]] ||
  fail "no COLMAP source in $source_dir; run scripts/install_deps.sh first"
[[ -f $patch_dir/series ]] || fail "missing $patch_dir/series"
mapfile -t patches < <(grep -v -E '^\s*(#|$)' "$patch_dir/series")

key=$( {
  cat "$source_dir/.colmap-extended-version"
  for p in "${patches[@]}"; do
    [[ -f $patch_dir/$p ]] || fail "series names $p, which is not in $patch_dir"
    echo "$p"; cat "$patch_dir/$p"
  done
  echo "${CMAKE_OPTIONS[*]}"
} | sha256sum | cut -c1-16)
if [[ ${1:-} == --print-key ]]; then echo "$key"; exit 0; fi

prefix=$cache/colmap-3.8-$key
if [[ -f $prefix/install/.complete ]]; then
  echo "[build_colmap] cached build $prefix" >&2
  echo "$prefix/install"
  exit 0
fi

mkdir -p "$cache"
exec 9>"$cache/build.lock"
flock 9  # one build per machine at a time; a second caller waits and then finds it cached
if [[ -f $prefix/install/.complete ]]; then echo "$prefix/install"; exit 0; fi

mkdir -p "$prefix"
if [[ ! -f $prefix/src/.patched ]]; then
  rm -rf "$prefix/src.tmp"
  cp -a "$source_dir" "$prefix/src.tmp"
  bash "$repo/scripts/apply_patch_series.sh" "$prefix/src.tmp" "$patch_dir"
  touch "$prefix/src.tmp/.patched"
  rm -rf "$prefix/src"
  mv "$prefix/src.tmp" "$prefix/src"
fi

# Relative paths in ccache's hash let a build with a new key reuse every unchanged object.
export CCACHE_BASEDIR=$prefix CCACHE_NOHASHDIR=1 CCACHE_COMPILERCHECK=content
echo "[build_colmap] configuring and building COLMAP in $prefix/build ($jobs jobs)" >&2
cmake -G Ninja -S "$prefix/src" -B "$prefix/build" -DCMAKE_INSTALL_PREFIX="$prefix/install" \
  "${CMAKE_OPTIONS[@]}" >"$prefix/configure.log" 2>&1 || { tail -n 40 "$prefix/configure.log" >&2; fail "configure failed"; }
ninja -C "$prefix/build" -j "$jobs" install >&2
touch "$prefix/install/.complete"
echo "$prefix/install"
