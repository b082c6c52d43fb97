#include "tests/support/synthetic_crops.h"

#include <random>

#include <opencv2/imgproc.hpp>

#include "model/network_input.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"

namespace colmapx::testing {

cv::Mat SyntheticPanorama(int seed, int width) {
  cv::Mat panorama(width / 2, width, CV_8UC3);
  cv::RNG rng(seed);
  rng.fill(panorama, cv::RNG::UNIFORM, 0, 60);
  for (int k = 0; k < 400; ++k) {
    const cv::Point centre(rng.uniform(0, width), rng.uniform(0, width / 2));
    cv::circle(panorama, centre, rng.uniform(2, 14),
               cv::Scalar(rng.uniform(0, 255), rng.uniform(0, 255), rng.uniform(0, 255)), cv::FILLED);
  }
  return panorama;
}

PairDataset SyntheticCropPairs(int count, int size, int seed) {
  const cv::Mat panorama = SyntheticPanorama(seed);
  std::mt19937_64 rng(seed);
  PairDataset data;
  data.images1 = torch::empty({count, 3, size, size}, torch::kUInt8);
  data.images2 = torch::empty({count, 3, size, size}, torch::kUInt8);
  data.cam2_from_cam1 = torch::empty({count, 4});
  data.views_deg = torch::empty({count, 4});
  for (int k = 0; k < count; ++k) {
    const OverlapClass c = static_cast<OverlapClass>(k % 3);
    const auto [v1, v2] = SampleViewPair(c, 30.0, rng);
    data.images1[k].copy_(RgbTensorFromImage(RenderPerspectiveCrop(panorama, v1, size, 90.0)));
    data.images2[k].copy_(RgbTensorFromImage(RenderPerspectiveCrop(panorama, v2, size, 90.0)));
    const QuaternionWxyz q = CropPairRotation(v1, v2);
    for (int i = 0; i < 4; ++i) data.cam2_from_cam1[k][i] = static_cast<float>(q(i));
    const double views[4] = {v1.yaw_deg, v1.pitch_deg, v2.yaw_deg, v2.pitch_deg};
    for (int i = 0; i < 4; ++i) data.views_deg[k][i] = static_cast<float>(views[i]);
    data.overlap.push_back(c);
  }
  return data;
}

int64_t CountParameters(const torch::nn::Module& module) {
  int64_t count = 0;
  for (const auto& parameter : module.parameters()) count += parameter.numel();
  return count;
}

RotationNetworkConfig SmallCompactConfig() {
  RotationNetworkConfig config = RotationNetworkConfig::Compact();
  config.image_size = 64;  // 4 x 4 tokens: fast enough for a unit test
  config.dropout = 0.0;    // deterministic, so that a resumed run can be compared bit for bit
  return config;
}

}  // namespace colmapx::testing
