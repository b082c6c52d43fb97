// The augmented pairs against real ones: a mirrored pair equals the crops of the mirrored panorama at the
// mirrored views with their own ground truth, a swapped pair the pair rendered in the other order.
#include "model/pair_augmentation.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "common/rotation_conventions.h"
#include "model/network_input.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/quaternion_rows.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

constexpr int kSize = 64;

// A batch of the given view pairs of one panorama, as the trainer holds it (uint8 images).
PairBatch CropPairs(const cv::Mat& panorama, const std::vector<std::pair<CropView, CropView>>& views) {
  std::vector<torch::Tensor> images1, images2, rotations, angles;
  for (const auto& [view1, view2] : views) {
    images1.push_back(RgbTensorFromImage(RenderPerspectiveCrop(panorama, view1, kSize, 90.0)));
    images2.push_back(RgbTensorFromImage(RenderPerspectiveCrop(panorama, view2, kSize, 90.0)));
    const QuaternionWxyz q = CropPairRotation(view1, view2);
    rotations.push_back(torch::tensor({q(0), q(1), q(2), q(3)}, torch::kFloat32));
    angles.push_back(torch::tensor({view1.yaw_deg, view1.pitch_deg, view2.yaw_deg, view2.pitch_deg}, torch::kFloat32));
  }
  return {torch::stack(images1), torch::stack(images2), torch::stack(rotations), torch::stack(angles)};
}

double MeanAbsoluteDifference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kFloat32) - b.to(torch::kFloat32)).abs().mean().item<double>();
}

void ExpectSamplesEqual(const PairBatch& got, const PairBatch& expected, int64_t row) {
  EXPECT_LT(MeanAbsoluteDifference(got.images1[row], expected.images1[row]), 0.5) << "sample " << row;
  EXPECT_LT(MeanAbsoluteDifference(got.images2[row], expected.images2[row]), 0.5) << "sample " << row;
  EXPECT_TRUE(
      IsSameRotation(QuaternionOfRow(got.cam2_from_cam1, row), QuaternionOfRow(expected.cam2_from_cam1, row), 1e-3))
      << "sample " << row;
  EXPECT_TRUE(torch::allclose(got.views_deg[row], expected.views_deg[row])) << "sample " << row;
}

const std::vector<std::pair<CropView, CropView>> kViews = {{{-40, 10}, {25, -15}}, {{170, 30}, {-95, 0}}};

TEST(PairAugmentation, AMirroredPairIsThePairOfTheMirroredPanoramaAtTheMirroredViews) {
  const cv::Mat panorama = testing::SyntheticPanorama(3);
  cv::Mat mirrored_panorama;
  cv::flip(panorama, mirrored_panorama, 1);
  PairBatch batch = CropPairs(panorama, kViews);
  const PairBatch original = batch;
  MirrorPairs(torch::tensor({true, false}), batch);

  std::vector<std::pair<CropView, CropView>> mirrored_views;
  for (const auto& [view1, view2] : kViews) {
    mirrored_views.push_back({{-view1.yaw_deg, view1.pitch_deg}, {-view2.yaw_deg, view2.pitch_deg}});
  }
  ExpectSamplesEqual(batch, CropPairs(mirrored_panorama, mirrored_views), 0);
  ExpectSamplesEqual(batch, original, 1);  // not selected: unchanged
  // The mirrored sample is a different pair, not the original again.
  EXPECT_GT(MeanAbsoluteDifference(batch.images1[0], original.images1[0]), 5.0);
}

TEST(PairAugmentation, ASwappedPairIsThePairInTheOtherOrder) {
  const cv::Mat panorama = testing::SyntheticPanorama(4);
  PairBatch batch = CropPairs(panorama, kViews);
  const PairBatch original = batch;
  SwapPairs(torch::tensor({false, true}), batch);

  std::vector<std::pair<CropView, CropView>> swapped_views;
  for (const auto& [view1, view2] : kViews) swapped_views.push_back({view2, view1});
  ExpectSamplesEqual(batch, CropPairs(panorama, swapped_views), 1);
  ExpectSamplesEqual(batch, original, 0);
}

}  // namespace
}  // namespace colmapx
