// SIFT + RANSAC recovers the rotation of an overlapping pair of real crops and refuses blank ones.
#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/sift_rotation_baseline.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

TEST(SiftBaseline, RecoversTheRotationOfAnOverlappingPairAndFailsOnBlankImages) {
  const cv::Mat panorama = testing::SyntheticPanorama(3, 1024);
  const CropView v1{10.0, 5.0}, v2{35.0, -5.0};
  const int size = 256;
  const SiftRotationEstimate estimate =
      EstimateRotationWithSift(RenderPerspectiveCrop(panorama, v1, size, 90.0),
                               RenderPerspectiveCrop(panorama, v2, size, 90.0), CropFocalLengthPx(size, 90.0));
  ASSERT_TRUE(estimate.has_estimate);
  EXPECT_LT(GeodesicErrorDeg(estimate.cam2_from_cam1, CropPairRotation(v1, v2)), 1.0);
  const cv::Mat blank(size, size, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_FALSE(EstimateRotationWithSift(blank, blank, CropFocalLengthPx(size, 90.0)).has_estimate);
}

TEST(SiftBaseline, OptionsCheckNamesTheBadValue) {
  SiftRotationOptions options;
  EXPECT_NO_THROW(options.Check());
  options.ratio = 1.5;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"sift_ratio", "1.5"});
  options = SiftRotationOptions();
  options.min_inliers = 2;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"sift_min_inliers"});
}

}  // namespace
}  // namespace colmapx
