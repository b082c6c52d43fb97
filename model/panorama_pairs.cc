#include "model/panorama_pairs.h"

namespace colmapx {
namespace {

uint64_t Fnv1a(const std::string& text, uint64_t hash = 1469598103934665603ull) {
  for (const unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  return hash;
}

}  // namespace

QuaternionWxyz CropPairRotation(const CropView& view1, const CropView& view2) {
  return QuaternionFromRotationMatrix(RelativeRotation(CropCamFromPanorama(view1), CropCamFromPanorama(view2)));
}

Eigen::Vector3d CropUpInCamera(const CropView& view) {
  return CropCamFromPanorama(view) * Eigen::Vector3d(0.0, -1.0, 0.0);
}

std::pair<CropView, CropView> SampleViewPair(OverlapClass overlap, double max_pitch_deg, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> yaw(-180.0, 180.0), pitch(-max_pitch_deg, max_pitch_deg);
  const CropView view1{yaw(rng), pitch(rng)};
  while (true) {
    const CropView view2{yaw(rng), pitch(rng)};
    const double angle = RotationAngleDeg(RotationMatrixFromQuaternion(CropPairRotation(view1, view2)));
    if (OverlapClassFromAngleDeg(angle) == overlap) return {view1, view2};
  }
}

std::string DatasetSplitOf(const std::string& group_id) {
  const uint64_t bucket = Fnv1a(group_id) % 10;
  return bucket == 0 ? "test" : bucket == 1 ? "val" : "train";
}

uint64_t PanoramaSeed(uint64_t seed, const std::string& panorama_id) {
  return Fnv1a(panorama_id, Fnv1a(std::to_string(seed)));
}

}  // namespace colmapx
