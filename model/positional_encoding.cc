#include "model/positional_encoding.h"

#include <cmath>

namespace colmapx {

namespace {

// (size, dim): row p holds sin and cos of (p + 0.5) / size * 2 pi * 10000^(-2k / dim), k < dim / 2.
torch::Tensor SinusoidTable(int size, int dim) {
  const torch::Tensor position = (torch::arange(size, torch::kDouble) + 0.5) / size * (2.0 * M_PI);
  const torch::Tensor frequency = torch::pow(10000.0, -torch::arange(0, dim, 2, torch::kDouble) / dim);
  const torch::Tensor angle = position.unsqueeze(1) * frequency.unsqueeze(0);
  return torch::stack({angle.sin(), angle.cos()}, 2).flatten(1).to(torch::kFloat32);
}

}  // namespace

LearnedPositionalEncoding2dImpl::LearnedPositionalEncoding2dImpl(int height, int width, int model_dim,
                                                                 bool sinusoid_init, double init_scale)
    : height(height), width(width) {
  rows = register_module("rows", torch::nn::Embedding(height, model_dim / 2));
  columns = register_module("columns", torch::nn::Embedding(width, model_dim / 2));
  torch::NoGradGuard no_grad;
  if (sinusoid_init) {
    rows->weight.copy_(SinusoidTable(height, model_dim / 2));
    columns->weight.copy_(SinusoidTable(width, model_dim / 2));
  }
  rows->weight.mul_(init_scale);
  columns->weight.mul_(init_scale);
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
