#!/usr/bin/env bash
# Real panoramas for the rotation network, from the packages scripts/install_deps.sh unpacks:
#   npm @pmndrs/assets 1.7.0 (CC0-1.0): 18 Poly Haven HDRIs, 512x256 EXR stored as base64 in hdri/*.exr.js
#   Debian open3d-gui-data (Expat): 9 HDR cube maps, KTX R11F_G11F_B10F, 6 x 256^2 (default_skybox, a
#   synthetic gradient, and the blurry *_ibl.ktx maps are left out)
# Usage: prepare_real_panoramas.sh OUTPUT   -> OUTPUT/panoramas/* and OUTPUT/panoramas.csv
# The split is fixed by hand (by panorama, same-named scenes of both sources together): test has 6
# panoramas, indoor and outdoor; val 3; train the other 18. Written beside OUTPUT, then renamed.
set -euo pipefail
[[ $# -eq 1 ]] || { echo "usage: $0 OUTPUT" >&2; exit 2; }
out=$1
cache=${COLMAP_EXTENDED_CACHE:-/var/cache/colmap-extended}/texture-packages
pmndrs=$cache/npm/pmndrs-assets-1.7.0/hdri
open3d=$cache/usr/share/open3d-gui/resources
for d in "$pmndrs" "$open3d"; do
  [[ -d $d ]] || { echo "$d: missing; run scripts/install_deps.sh first" >&2; exit 1; }
done
if [[ -e $out && ! -f $out/panoramas.csv ]]; then
  echo "$out: exists and is not a panorama folder (no panoramas.csv); not overwriting it" >&2
  exit 1
fi

# source name kind split
readonly PANORAMAS="
pmndrs apartment indoor train
pmndrs bridge indoor train
pmndrs city outdoor test
pmndrs dawn outdoor train
pmndrs esplanade indoor train
pmndrs forest outdoor test
pmndrs hall indoor train
pmndrs lab indoor val
pmndrs lobby indoor test
pmndrs night outdoor train
pmndrs park outdoor train
pmndrs sky outdoor train
pmndrs studio indoor train
pmndrs sunrise outdoor val
pmndrs sunset outdoor train
pmndrs venice outdoor train
pmndrs warehouse indoor train
pmndrs workshop indoor test
open3d brightday outdoor train
open3d crossroads outdoor train
open3d hall indoor train
open3d konzerthaus outdoor test
open3d nightlights outdoor train
open3d park outdoor train
open3d park2 outdoor train
open3d pillars outdoor test
open3d streetlamp outdoor val"

partial=$out.partial
rm -rf "$partial"
mkdir -p "$partial/panoramas"
csv=$partial/panoramas.csv
echo "panorama_id,scene_id,kind,view,file,split,source,licence" > "$csv"
while read -r source name kind split; do
  [[ -n $source ]] || continue
  id=${source}_$name
  if [[ $source == pmndrs ]]; then
    file=panoramas/$id.exr
    sed -E "s/.*base64,([^']*)'.*/\1/" "$pmndrs/$name.exr.js" | base64 -d > "$partial/$file"
    licence=CC0-1.0
    origin="npm @pmndrs/assets 1.7.0 hdri/$name.exr.js"
  else
    file=panoramas/$id.ktx
    cp "$open3d/${name}_skybox.ktx" "$partial/$file"
    licence=Expat
    origin="Debian open3d-gui-data resources/${name}_skybox.ktx"
  fi
  echo "$id,$id,$kind,0,$file,$split,$origin,$licence" >> "$csv"
done <<< "$PANORAMAS"
rm -rf "$out"
mv "$partial" "$out"
echo "[prepare_real_panoramas] $(($(wc -l < "$out/panoramas.csv") - 1)) panoramas -> $out/panoramas.csv"
