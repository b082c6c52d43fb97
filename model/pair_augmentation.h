// Augmentations of training pairs whose ground truth stays exact: the two crops exchanged, and both crops
// mirrored left-right (a pair of the mirrored scene; the crops have no roll, so it is as plausible a pair).
#pragma once

#include <torch/torch.h>

namespace colmapx {

// A batch of B pairs: images (B, 3, S, S), cam2_from_cam1 (B, 4) as w, x, y, z, and the crops' views
// (B, 4) as yaw1, pitch1, yaw2, pitch2 in degrees (the bins heads' labels).
struct PairBatch {
  torch::Tensor images1, images2, cam2_from_cam1, views_deg;
};

// The samples where `selected` (B, bool) holds, in the other order: images and views exchanged, the
// ground truth inverted.
void SwapPairs(const torch::Tensor& selected, PairBatch& batch);

// The samples where `selected` holds with both crops mirrored left-right: the ground truth mirrored
// (MirroredPairRotation of common/rotation_conventions.h), each yaw negated.
void MirrorPairs(const torch::Tensor& selected, PairBatch& batch);

}  // namespace colmapx
