// Images -> the rotation network's input: RGB, [0, 1], ImageNet mean/std normalization.
#pragma once

#include <torch/torch.h>
#include <opencv2/core.hpp>

namespace colmapx {

// An 8-bit BGR cv::Mat of size S x S -> (3, S, S) uint8 RGB tensor (stored compactly for datasets).
torch::Tensor RgbTensorFromImage(const cv::Mat& bgr);

// (B, 3, S, S) uint8 RGB -> (B, 3, S, S) float, ImageNet-normalized.
torch::Tensor NormalizeForNetwork(const torch::Tensor& rgb_uint8);

// Any-size 8-bit BGR image -> the network's square crop: the centre crop whose horizontal field of view is
// `fov_deg` when the image's focal length `focal_px` is known (> 0), else the largest centred square,
// resized to `size` with area averaging. Throws std::invalid_argument when the image's field of view is
// narrower than fov_deg.
cv::Mat NetworkCropOfImage(const cv::Mat& bgr, int size, double fov_deg, double focal_px);

}  // namespace colmapx
