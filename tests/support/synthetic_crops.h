// Helpers for model tests: crops of synthetic textured panoramas (no files, deterministic), sizes.
#pragma once

#include <opencv2/core.hpp>

#include "model/rotation_network_config.h"
#include "model/rotation_training.h"

namespace colmapx::testing {

// Blobs of random colour and size on a dark noise background, so that crops have structure to match.
cv::Mat SyntheticPanorama(int seed, int width = 512);

// The inside of a box room whose walls are the panorama's world axes, seen from off its centre: every
// face tiled in its own two colours, so that crops show line segments along the three axes only.
cv::Mat BoxRoomPanorama(int width = 1024);

// `count` pairs of `size`-pixel crops of one synthetic panorama, overlap classes in turn.
PairDataset SyntheticCropPairs(int count, int size, int seed);

int64_t CountParameters(const torch::nn::Module& module);

// The compact preset at 64 px (4 x 4 tokens) without dropout: fast and deterministic for unit tests.
RotationNetworkConfig SmallCompactConfig();

}  // namespace colmapx::testing
