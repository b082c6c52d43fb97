// Cai et al.'s "ResUNet" feature extractor as the cascaded-attention paper uses it: no skip
// concatenation, no pretraining; 3 x S x S ImageNet-normalized input -> C x S/4 x S/4 features (with
// config.upsampling_stages = 2, as Cai et al.; S/8 or S/16 with fewer stages).
#pragma once

#include <torch/torch.h>

#include "model/rotation_network_config.h"

namespace colmapx {

// Pre-activation bottleneck (expansion 4): a = relu(bn1(x)); shortcut = conv1x1(a) when the shape
// changes, else x; h = conv1x1 -> bn, relu -> conv3x3(stride) -> bn, relu -> conv1x1; out = h + shortcut.
struct PreActBottleneckImpl : torch::nn::Module {
  PreActBottleneckImpl(int in_channels, int planes, int stride);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr}, bn3{nullptr};
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  torch::nn::Conv2d shortcut{nullptr};  // empty when the identity is used
};
TORCH_MODULE(PreActBottleneck);

// Conv (with bias) -> BatchNorm -> ELU.
struct ConvBnEluImpl : torch::nn::Module {
  ConvBnEluImpl(int in_channels, int out_channels, int kernel_size);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
};
TORCH_MODULE(ConvBnElu);

struct ResUNetBackboneImpl : torch::nn::Module {
  explicit ResUNetBackboneImpl(const RotationNetworkConfig& config);
  // (B, 3, S, S) -> (B, C, S/4, S/4)
  torch::Tensor forward(const torch::Tensor& images);

  torch::nn::Conv2d stem{nullptr};
  torch::nn::BatchNorm2d stem_bn{nullptr};
  torch::nn::Sequential stage1{nullptr}, stage2{nullptr}, stage3{nullptr};
  ConvBnElu upconv4{nullptr}, iconv4{nullptr};  // empty with fewer than 1 upsampling stage
  ConvBnElu upconv3{nullptr}, iconv3{nullptr};  // empty with fewer than 2
  ConvBnElu outconv{nullptr};
};
TORCH_MODULE(ResUNetBackbone);

}  // namespace colmapx
