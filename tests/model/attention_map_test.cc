// attention_map_renderer: the picture puts each token's heat where the token is, and the command renders
// the shipped network's encoder attention for a pair of real files.
#include "model/attention_maps.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "model/panorama_crops.h"
#include "tests/support/synthetic_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

// Where the JET map is reddest: the hottest point of a panel.
cv::Point ReddestPixel(const cv::Mat& panel) {
  cv::Mat channels[3];
  cv::split(panel, channels);
  cv::Mat redness;
  cv::subtract(channels[2], channels[0], redness, cv::noArray(), CV_32F);
  cv::Point location;
  cv::minMaxLoc(redness, nullptr, nullptr, nullptr, &location);
  return location;
}

TEST(AttentionMaps, HeatLiesOnTheAttendedToken) {
  const int grid = 8, tokens = grid * grid, query = 2 * grid + 1, attended = 5 * grid + 6;  // (row 5, column 6)
  torch::Tensor one_to_two = torch::full({tokens, tokens}, 0.1f / tokens);
  one_to_two[query][attended] = 1.0f;
  const torch::Tensor two_to_one = torch::full({tokens, tokens}, 1.0f / tokens);
  const cv::Mat gray(128, 128, CV_8UC3, cv::Scalar(128, 128, 128));
  AttentionPicture picture;
  picture.query_token = query;
  const cv::Mat canvas = RenderAttentionPicture(gray, gray, one_to_two, two_to_one, picture);
  ASSERT_EQ(canvas.size(), cv::Size(2 * 256 + 4, 256));
  const cv::Point hottest = ReddestPixel(canvas(cv::Rect(256 + 4, 0, 256, 256)));
  EXPECT_EQ(hottest.x / 32, 6);
  EXPECT_EQ(hottest.y / 32, 5);
  EXPECT_EQ(TokenUnderPixel(1.5 * 16, 2.5 * 16, 128, grid), query);
  EXPECT_THROW(RenderAttentionPicture(gray, gray, torch::ones({10, 10}), torch::ones({10, 10}), picture),
               std::invalid_argument);
}

TEST(AttentionMapRenderer, RendersTheShippedNetworksAttentionForAPair) {
  const auto folder = testing::ScratchFolder("attention_map_renderer");
  const cv::Mat panorama = testing::SyntheticPanorama(5);
  const std::string image1 = (folder / "a.png").string(), image2 = (folder / "b.png").string();
  cv::imwrite(image1, RenderPerspectiveCrop(panorama, {0, 0}, 200, 90.0));
  cv::imwrite(image2, RenderPerspectiveCrop(panorama, {30, 10}, 200, 90.0));
  const std::string output = (folder / "attention.png").string();
  const auto run = [&](const std::string& extra) {
    return testing::RunCommand(testing::ColmapExtended() + " attention_map_renderer --image_path1 " + image1 +
                               " --image_path2 " + image2 + " --output_path " + output + " --panel_size 128" + extra);
  };
  const auto result = run(" --query_x 100 --query_y 100");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("query token 36"), std::string::npos) << result.output;  // centre of 8 x 8 tokens
  const cv::Mat picture = cv::imread(output);
  EXPECT_EQ(picture.size(), cv::Size(2 * 128 + 4, 128));
  const auto bad_layer = run(" --layer 7");
  EXPECT_NE(bad_layer.exit_code, 0);
  EXPECT_NE(bad_layer.output.find("--layer 7: the encoder has 2 layers"), std::string::npos) << bad_layer.output;
}

}  // namespace
}  // namespace colmapx
