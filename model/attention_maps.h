// Pictures of the cross-image encoder's attention for a pair (the paper's Fig. 5): the two crops side by
// side with a heat map over each.
#pragma once

#include <torch/torch.h>
#include <opencv2/core.hpp>

namespace colmapx {

struct AttentionPicture {
  int panel_size = 256;  // pixels per image panel
  // -1: each panel shows how much attention its tokens receive from the other image's queries (where each
  // image looks in the other). >= 0: the token of image 1 (row-major on the token grid) whose attention
  // over image 2 is shown; it is marked with a circle in panel 1.
  int query_token = -1;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// image1, image2: the network's 8-bit BGR crops. one_to_two, two_to_one: (N, N) head-averaged weights of
// one pair (CrossImageEncoderImpl::AttentionWeights without the batch dimension), N a square number.
// Returns an 8-bit BGR picture of 2 * panel_size + gap by panel_size pixels; heat maps are normalized to
// their maximum and blended over the images with the JET colour map. Throws std::invalid_argument for
// shapes that do not fit.
cv::Mat RenderAttentionPicture(const cv::Mat& image1, const cv::Mat& image2, const torch::Tensor& one_to_two,
                               const torch::Tensor& two_to_one, const AttentionPicture& picture);

// The token (row-major on a grid of `grid` x `grid`) under pixel (column, row) of an image of `size` pixels.
int TokenUnderPixel(double column, double row, int size, int grid);

}  // namespace colmapx
