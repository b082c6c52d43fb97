// Learned 2-D positional encoding: a learned 1-D table for rows and one for columns, model_dim / 2 each,
// concatenated; token k of an H x W map is at row k / W, column k % W (row-major flattening).
#pragma once

#include <torch/torch.h>

namespace colmapx {

struct LearnedPositionalEncoding2dImpl : torch::nn::Module {
  // `sinusoid_init`: the tables start as sines and cosines of (position + 0.5) / size * 2 pi at frequencies
  // 10000^(-2k / (model_dim / 2)) (DETR's), else N(0, 1); either times `init_scale`.
  LearnedPositionalEncoding2dImpl(int height, int width, int model_dim, bool sinusoid_init = false,
                                  double init_scale = 1.0);
  // (H * W, 1, D), to add to sequence-first tokens (H * W, B, D).
  torch::Tensor forward();

  int height, width;
  torch::nn::Embedding rows{nullptr}, columns{nullptr};
};
TORCH_MODULE(LearnedPositionalEncoding2d);

// (B, D, H, W) -> sequence-first tokens (H * W, B, D), token k = (row k / W, column k % W). A permute, not
// a view: viewing (B, D, H, W) as (B, H * W, D) scrambles channels and positions.
torch::Tensor FeatureMapToTokens(const torch::Tensor& features);

}  // namespace colmapx
