#include "model/image_pair_rotation.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/rotation_conventions.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

QuaternionWxyz QuaternionOf(const nlohmann::json& values) {
  return QuaternionWxyz(values.at(0), values.at(1), values.at(2), values.at(3));
}

// Two crops of a box room, 30 deg apart, through the shipped weights: without the snap the report has no
// manhattan_snap entry; with it, the estimate lands on the rotation the two crops' frames allow (the truth,
// within the frames' error) and the network's own estimate is reported beside it.
TEST(ImagePairRotation, TheManhattanSnapMovesTheEstimateOntoTheFramesAndReportsTheNetworks) {
  const std::filesystem::path folder = testing::ScratchFolder("image_pair_rotation_snap");
  const cv::Mat room = testing::BoxRoomPanorama();
  const CropView view1{10, 5}, view2{40, -10};
  const std::string image1 = (folder / "a.png").string(), image2 = (folder / "b.png").string();
  cv::imwrite(image1, RenderPerspectiveCrop(room, view1, 256, 90.0));
  cv::imwrite(image2, RenderPerspectiveCrop(room, view2, 256, 90.0));
  const QuaternionWxyz truth = CropPairRotation(view1, view2);

  ImagePairRotationOptions options;
  options.num_threads = 1;
  const nlohmann::json plain = EstimateImagePairRotation(image1, image2, "", options);
  EXPECT_FALSE(plain.contains("manhattan_snap"));

  options.manhattan_snap_max_sigmas = 1e6;  // only the 45 deg cap
  const nlohmann::json snapped = EstimateImagePairRotation(image1, image2, (folder / "out.json").string(), options);
  ASSERT_TRUE(snapped.contains("manhattan_snap"));
  EXPECT_TRUE(snapped["manhattan_snap"]["snapped"].get<bool>());
  EXPECT_LT(GeodesicErrorDeg(QuaternionOf(snapped["quaternion_wxyz"]), truth), 1.5);
  EXPECT_TRUE(IsSameRotation(QuaternionOf(snapped["manhattan_snap"]["network_quaternion_wxyz"]),
                             QuaternionOf(plain["quaternion_wxyz"]), 1e-3));
  EXPECT_TRUE(std::filesystem::exists(folder / "out.json"));
}

}  // namespace
}  // namespace colmapx
