// The pair manifest (CSV) shared by the data generator, trainer, evaluator and baselines:
//   pair_id,panorama_id,panorama_id2,image1,image2,yaw1_deg,pitch1_deg,yaw2_deg,pitch2_deg,qw,qx,qy,qz,overlap
// Lines starting with '#' are comments (the generator records its seed and options there). Image paths are
// relative to the manifest's folder. q = cam2_from_cam1 in COLMAP camera axes; overlap is Large, Small or
// None (common/rotation_conventions.h). panorama_id2 differs from panorama_id only for pairs of two
// viewpoints (the -T variant).
#pragma once

#include <string>
#include <vector>

#include "common/rotation_conventions.h"
#include "model/panorama_crops.h"

namespace colmapx {

struct PairRecord {
  std::string pair_id;
  std::string panorama_id, panorama_id2;
  std::string image1, image2;  // as in the file (relative); ReadPairManifest also fills the resolved paths
  std::string image1_path, image2_path;
  CropView view1, view2;
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);
  OverlapClass overlap = OverlapClass::kLarge;
};

// Throws std::runtime_error naming the file and line for a malformed row, a non-unit quaternion or an
// overlap class that disagrees with the quaternion's angle.
std::vector<PairRecord> ReadPairManifest(const std::string& path);

// The manifest text, with `comment` lines first (each prefixed by "# ").
std::string PairManifestText(const std::vector<PairRecord>& pairs, const std::vector<std::string>& comment);

OverlapClass OverlapClassFromName(const std::string& name);  // throws std::invalid_argument

}  // namespace colmapx
