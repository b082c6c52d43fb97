#include "tests/support/synthetic_crops.h"

#include <cmath>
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

cv::Mat BoxRoomPanorama(int width) {
  // Distances from the camera to the faces: -x, +x, -y (ceiling), +y (floor), -z, +z; metres.
  const double near_face[3] = {2.3, 1.4, 3.1}, far_face[3] = {3.7, 1.2, 2.2};
  const cv::Vec3b colours[6][2] = {{{40, 60, 200}, {200, 210, 230}}, {{30, 150, 60}, {220, 230, 210}},
                                   {{90, 90, 90}, {240, 240, 240}},  {{20, 60, 120}, {150, 170, 200}},
                                   {{160, 40, 40}, {230, 200, 200}}, {{100, 30, 120}, {210, 190, 220}}};
  cv::Mat panorama(width / 2, width, CV_8UC3);
  for (int row = 0; row < panorama.rows; ++row) {
    for (int column = 0; column < panorama.cols; ++column) {
      const Eigen::Vector3d direction = PanoramaDirectionOfPixel(column, row, panorama.cols, panorama.rows);
      int axis = 0;
      double distance = 1e9;
      for (int i = 0; i < 3; ++i) {
        if (std::abs(direction(i)) < 1e-12) continue;
        const double t = (direction(i) < 0 ? near_face[i] : far_face[i]) / std::abs(direction(i));
        if (t < distance) {
          distance = t;
          axis = i;
        }
      }
      const Eigen::Vector3d hit = distance * direction;
      const int u = static_cast<int>(std::floor(hit((axis + 1) % 3) / 0.6 + 100));
      const int v = static_cast<int>(std::floor(hit((axis + 2) % 3) / 0.45 + 100));
      panorama.at<cv::Vec3b>(row, column) = colours[2 * axis + (direction(axis) > 0)][(u + v) % 2];
    }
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
