#include "model/positional_encoding.h"

namespace colmapx {

LearnedPositionalEncoding2dImpl::LearnedPositionalEncoding2dImpl(int height, int width, int model_dim)
    : height(height), width(width) {
  rows = register_module("rows", torch::nn::Embedding(height, model_dim / 2));
  columns = register_module("columns", torch::nn::Embedding(width, model_dim / 2));
}

torch::Tensor LearnedPositionalEncoding2dImpl::forward() {
  const auto device = rows->weight.device();
  const torch::Tensor k = torch::arange(height * width, torch::TensorOptions().dtype(torch::kLong).device(device));
  const torch::Tensor encoding =
      torch::cat({rows(torch::div(k, width, "floor")), columns(torch::remainder(k, width))}, /*dim=*/1);
  return encoding.unsqueeze(1);
}

torch::Tensor FeatureMapToTokens(const torch::Tensor& features) { return features.flatten(2).permute({2, 0, 1}); }

}  // namespace colmapx
