// Images -> the rotation network's input: RGB, [0, 1], ImageNet mean/std normalization.
#pragma once

#include <torch/torch.h>
#include <opencv2/core.hpp>

#include "model/rotation_network_config.h"

namespace colmapx {

// An 8-bit BGR cv::Mat of size S x S -> (3, S, S) uint8 RGB tensor (stored compactly for datasets).
torch::Tensor RgbTensorFromImage(const cv::Mat& bgr);

// (B, 3, S, S) uint8 RGB -> (B, 3, S, S) float, ImageNet-normalized.
torch::Tensor NormalizeForNetwork(const torch::Tensor& rgb_uint8);

// Any-size 8-bit BGR image -> the network's square crop: the centred square whose field of view is
// `fov_deg` when the image's focal length `focal_px` is known (> 0), else the largest centred square,
// resized to `size`. An image narrower than fov_deg is centred on a black square of that field of view,
// so that the crop's geometry (focal length size / 2 / tan(fov / 2)) still holds.
// Throws std::invalid_argument unless 0 < fov_deg < 180.
cv::Mat NetworkCropOfImage(const cv::Mat& bgr, int size, double fov_deg, double focal_px);

// Where pixel (column, row) of an image of `image_size` lands in its NetworkCropOfImage crop of `size`.
cv::Point2d NetworkCropPixel(const cv::Size& image_size, int size, double fov_deg, double focal_px, double column,
                             double row);

}  // namespace colmapx
