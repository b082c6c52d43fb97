#include "model/attention_maps.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "common/option_checks.h"

namespace colmapx {
namespace {

constexpr int kGap = 4;

cv::Mat HeatOverlay(const cv::Mat& image, const torch::Tensor& heat, int grid, int panel_size) {
  const torch::Tensor values = heat.to(torch::kFloat32).contiguous();
  cv::Mat small(grid, grid, CV_32F);
  std::memcpy(small.data, values.data_ptr<float>(), sizeof(float) * grid * grid);
  double max_value = 0.0;
  cv::minMaxLoc(small, nullptr, &max_value);
  if (max_value > 0.0) small /= max_value;
  cv::Mat large, heat8, coloured, base, blended;
  cv::resize(small, large, cv::Size(panel_size, panel_size), 0, 0, cv::INTER_LINEAR);
  large.convertTo(heat8, CV_8U, 255.0);
  cv::applyColorMap(heat8, coloured, cv::COLORMAP_JET);
  cv::resize(image, base, cv::Size(panel_size, panel_size), 0, 0, cv::INTER_AREA);
  cv::addWeighted(base, 0.5, coloured, 0.5, 0.0, blended);
  return blended;
}

}  // namespace

int TokenUnderPixel(double column, double row, int size, int grid) {
  const int c = std::clamp(static_cast<int>(column * grid / size), 0, grid - 1);
  const int r = std::clamp(static_cast<int>(row * grid / size), 0, grid - 1);
  return r * grid + c;
}

cv::Mat RenderAttentionPicture(const cv::Mat& image1, const cv::Mat& image2, const torch::Tensor& one_to_two,
                               const torch::Tensor& two_to_one, const AttentionPicture& picture) {
  if (one_to_two.dim() != 2 || one_to_two.size(0) != one_to_two.size(1) ||
      !one_to_two.sizes().equals(two_to_one.sizes())) {
    throw std::invalid_argument("attention weights must be two N x N matrices");
  }
  const int64_t tokens = one_to_two.size(0);
  const int grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(tokens))));
  if (grid * grid != tokens)
    throw std::invalid_argument("attention over " + std::to_string(tokens) + " tokens is not a square grid");
  if (picture.query_token >= tokens)
    throw std::invalid_argument("query token " + std::to_string(picture.query_token) + " of " + std::to_string(tokens));
  torch::Tensor heat1, heat2;
  if (picture.query_token < 0) {
    heat1 = two_to_one.sum(0);  // attention image 1's tokens receive from image 2's queries
    heat2 = one_to_two.sum(0);
  } else {
    heat1 = torch::zeros({tokens});
    heat1[picture.query_token] = 1.0;
    heat2 = one_to_two[picture.query_token];
  }
  const int s = picture.panel_size;
  cv::Mat canvas(s, 2 * s + kGap, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat panel1 = HeatOverlay(image1, heat1, grid, s), panel2 = HeatOverlay(image2, heat2, grid, s);
  if (picture.query_token >= 0) {
    const double cell = static_cast<double>(s) / grid;
    const cv::Point centre(static_cast<int>((picture.query_token % grid + 0.5) * cell),
                           static_cast<int>((picture.query_token / grid + 0.5) * cell));
    cv::circle(panel1, centre, std::max(3, static_cast<int>(cell / 2)), cv::Scalar(255, 255, 255), 2);
  }
  panel1.copyTo(canvas(cv::Rect(0, 0, s, s)));
  panel2.copyTo(canvas(cv::Rect(s + kGap, 0, s, s)));
  return canvas;
}

void AttentionPicture::Check() const {
  CheckOptionInRange("panel_size", panel_size, 16, 4096);
  if (query_token < -1) ThrowInvalidOption("query_token", ">= -1", query_token);
}

}  // namespace colmapx
