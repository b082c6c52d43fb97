// Helpers for model tests: crops of synthetic textured panoramas (no files, deterministic), sizes.
#pragma once

#include <opencv2/core.hpp>

#include "model/rotation_network_config.h"
#include "model/rotation_training.h"

namespace colmapx::testing {

// Blobs of random colour and size on a dark noise background, so that crops have structure to match.
cv::Mat SyntheticPanorama(int seed, int width = 512);

// `count` pairs of `size`-pixel crops of one synthetic panorama, overlap classes in turn.
PairDataset SyntheticCropPairs(int count, int size, int seed);

int64_t CountParameters(const torch::nn::Module& module);

// The compact preset at 64 px (4 x 4 tokens) without dropout: fast and deterministic for unit tests.
RotationNetworkConfig SmallCompactConfig();

}  // namespace colmapx::testing
