#!/usr/bin/env bash
# Installs every build and test dependency of colmap-extended from Debian packages by name, and fetches
# COLMAP 3.8's Debian source package. Idempotent; run as root. Host names are never written here: the
# deb-src entries are derived from the machine's own apt sources.
set -euo pipefail

readonly COLMAP_SOURCE_VERSION="3.8-1"
readonly SOURCE_CACHE="${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/source"

log() { echo "[install_deps] $*"; }

if [[ $(id -u) -ne 0 ]]; then
  echo "install_deps.sh: must run as root (apt-get install)" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive

# --- enable source packages (deb-src) derived from the existing deb entries --------------------------
enable_deb_src() {
  local derived=/etc/apt/sources.list.d/colmap-extended-src.sources
  local legacy=/etc/apt/sources.list.d/colmap-extended-src.list
  if grep -rqsE '^\s*(Types:.*deb-src|deb-src\s)' /etc/apt/sources.list /etc/apt/sources.list.d/; then
    return 1  # already enabled
  fi
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [[ -f $f && $f != "$derived" ]] || continue
    # deb822 stanzas: keep only Debian-archive stanzas (Signed-By the Debian keyring), retype them.
    awk 'BEGIN{RS=""; ORS="\n\n"} /debian-archive-keyring/ && /Types:[^\n]*deb/ {
           sub(/Types:[^\n]*/, "Types: deb-src"); print }' "$f" >>"$derived"
  done
  # One-line format: the lines of this Debian release (its codename, e.g. bookworm-updates), retyped.
  local codename
  codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [[ -f $f && $f != "$legacy" && -n $codename ]] || continue
    sed -nE 's/^\s*deb(\s+\[[^]]*\])?\s+/deb-src\1 /p' "$f" | grep -E "\s${codename}(-[a-z]+)?\s" >>"$legacy" || true
  done
  log "derived deb-src entries from the machine's apt sources"
  return 0
}

stamp=/var/lib/colmap-extended-apt-updated
if enable_deb_src || [[ ! -f $stamp ]] || [[ -n $(find "$stamp" -mmin +1440 2>/dev/null) ]]; then
  apt-get update -qq
  touch "$stamp"
fi

# --- packages ---------------------------------------------------------------------------------------
readonly PACKAGES=(
  # toolchain and build speed
  build-essential cmake ninja-build ccache git pkg-config dpkg-dev quilt patch
  # COLMAP 3.8 build dependencies (what its Debian source package builds with, minus GUI/CUDA/CGAL)
  libboost-filesystem-dev libboost-graph-dev libboost-program-options-dev libboost-system-dev
  libboost-test-dev libeigen3-dev libflann-dev libfreeimage-dev libgoogle-glog-dev libgflags-dev
  libmetis-dev libsqlite3-dev libglew-dev qtbase5-dev libqt5opengl5-dev libsuitesparse-dev
  liblz4-dev libceres-dev
  # our code
  libopencv-dev libtorch-dev libopenblas0-pthread libgtest-dev libgmock-dev nlohmann-json3-dev
  # test scenes and independent reader
  povray povray-includes colmap sqlite3 python3 python3-numpy
  # training data (textures downscaled once before rendering) and learning-curve plots
  python3-pil python3-matplotlib clang
  # benchmark only: the network in PyTorch-Python eager mode beside ours (scripts/bench_rotation_network.sh)
  python3-torch
  # sharded prior estimation on a one-node Slurm cluster (tests/slurm/; no service is started at install)
  slurmctld slurmd slurm-client munge
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  log "installing ${#missing[@]} packages: ${missing[*]}"
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  log "all packages present"
fi

# LibTorch is ~40% faster with OpenBLAS than with the ATLAS BLAS that COLMAP's deps pull in.
for alt in libblas.so.3 liblapack.so.3; do
  target=$(update-alternatives --list "${alt}-x86_64-linux-gnu" 2>/dev/null | grep openblas-pthread | head -n1 || true)
  [[ -n $target ]] && update-alternatives --set "${alt}-x86_64-linux-gnu" "$target" >/dev/null
done

# --- COLMAP source package --------------------------------------------------------------------------
src_dir="$SOURCE_CACHE/colmap-3.8"
if [[ ! -f $src_dir/.colmap-extended-version ]]; then
  mkdir -p "$SOURCE_CACHE"
  tmp=$(mktemp -d "$SOURCE_CACHE/fetch.XXXXXX")
  (cd "$tmp" && apt-get source -qq --download-only "colmap=$COLMAP_SOURCE_VERSION")
  dsc=$(ls "$tmp"/colmap_*.dsc)
  version=$(sed -n 's/^Version: //p' "$dsc")
  if [[ $version != "$COLMAP_SOURCE_VERSION" ]]; then
    echo "install_deps.sh: fetched COLMAP source $version, expected $COLMAP_SOURCE_VERSION ($dsc)" >&2
    exit 1
  fi
  (cd "$tmp" && dpkg-source -x "$(basename "$dsc")" colmap-3.8 >/dev/null)
  echo "$version" >"$tmp/colmap-3.8/.colmap-extended-version"
  rm -rf "$src_dir"
  mv "$tmp/colmap-3.8" "$src_dir"
  rm -rf "$tmp"
  log "COLMAP source $version unpacked in $src_dir"
else
  log "COLMAP source $(cat "$src_dir/.colmap-extended-version") already in $src_dir"
fi

# --- data packages, extracted, not installed -----------------------------------------------------------
# Photo textures for the rendered scenes (scripts/scenes/SOURCES.md, scripts/data/README.md) and
# open3d-gui-data's HDR cube maps, real panoramas for the rotation network (scripts/data/README.md).
readonly TEXTURE_PACKAGES=(cube2-data python3-skimage plasma-workspace-wallpapers open3d-gui-data)
texture_root="${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/texture-packages"
for p in "${TEXTURE_PACKAGES[@]}"; do
  [[ -f $texture_root/.$p.extracted ]] && continue
  tmp=$(mktemp -d)
  (cd "$tmp" && apt-get download -qq "$p" 2>/dev/null)
  mkdir -p "$texture_root"
  dpkg -x "$tmp"/*.deb "$texture_root"
  rm -rf "$tmp"
  touch "$texture_root/.$p.extracted"
  log "extracted texture package $p into $texture_root"
done

# --- npm @pmndrs/assets: 18 CC0 HDRI panoramas (base64 EXR inside hdri/*.exr.js), unpacked, pinned -------
readonly PMNDRS_ASSETS_VERSION=1.7.0
pmndrs_dir="$texture_root/npm/pmndrs-assets-$PMNDRS_ASSETS_VERSION"
if [[ ! -f $pmndrs_dir/.unpacked ]]; then
  command -v npm >/dev/null || apt-get install -y -qq npm
  tmp=$(mktemp -d)
  (cd "$tmp" && npm pack --silent "@pmndrs/assets@$PMNDRS_ASSETS_VERSION" >/dev/null)
  mkdir -p "$pmndrs_dir"
  tar -xzf "$tmp"/pmndrs-assets-*.tgz -C "$pmndrs_dir" --strip-components=1 package/hdri package/package.json
  rm -rf "$tmp"
  touch "$pmndrs_dir/.unpacked"
  log "unpacked npm @pmndrs/assets $PMNDRS_ASSETS_VERSION into $pmndrs_dir"
fi
