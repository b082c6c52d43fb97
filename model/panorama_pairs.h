// Sampling crop pairs of a panorama by overlap class, and the train/val/test split by panorama or scene.
#pragma once

#include <random>
#include <string>
#include <utility>

#include "common/rotation_conventions.h"
#include "model/panorama_crops.h"

namespace colmapx {

// Yaw uniform in [-180, 180), pitch uniform in [-max_pitch_deg, max_pitch_deg], roll 0; the second view
// drawn until the pair's relative rotation falls in `overlap`.
std::pair<CropView, CropView> SampleViewPair(OverlapClass overlap, double max_pitch_deg, std::mt19937_64& rng);

// cam2_from_cam1 of two crops of one panorama (or of two panoramas with the same orientation).
QuaternionWxyz CropPairRotation(const CropView& view1, const CropView& view2);
// The panorama's up direction in the crop camera's frame (COLMAP axes: y points down).
Eigen::Vector3d CropUpInCamera(const CropView& view);

// "train", "val" or "test", from a stable hash of the group (a scene for rendered panoramas, else the
// panorama): 10% test, 10% validation. Every crop of a group lands in the same split.
std::string DatasetSplitOf(const std::string& group_id);

// A seed for one panorama's pairs from the run's seed, so that each panorama's pairs do not depend on the
// order or number of the others.
uint64_t PanoramaSeed(uint64_t seed, const std::string& panorama_id);

}  // namespace colmapx
