#include "model/dense_correlation_network.h"

#include <cmath>
#include <stdexcept>

namespace colmapx {
namespace {

int PooledSize(int size) { return size >= 2 ? size / 2 : size; }

// Each head halves the volume's spatial size twice by stride and twice by pooling, as long as it is >= 2.
int FlattenedHeadSize(int volume_size, const DenseCorrVolConfig& config) {
  int size = PooledSize(std::max(1, (volume_size + 1) / 2));
  size = PooledSize(std::max(1, (size + 1) / 2));
  return 4 * config.head_planes[1] * size * size;
}

torch::Tensor PoolIfLarge(const torch::Tensor& x) { return x.size(-1) >= 2 ? torch::avg_pool2d(x, 2) : x; }

}  // namespace

AngleClassificationHeadImpl::AngleClassificationHeadImpl(int volume_channels, int volume_size,
                                                         const DenseCorrVolConfig& config) {
  block1 = register_module("block1", PreActBottleneck(volume_channels, config.head_planes[0], 2));
  block2 = register_module("block2", PreActBottleneck(4 * config.head_planes[0], config.head_planes[1], 2));
  hidden = register_module("hidden", torch::nn::Linear(FlattenedHeadSize(volume_size, config), config.head_hidden_dim));
  logits = register_module("logits", torch::nn::Linear(config.head_hidden_dim, config.angle_bins));
}

torch::Tensor AngleClassificationHeadImpl::forward(const torch::Tensor& volume) {
  torch::Tensor x = PoolIfLarge(block1(volume));
  x = PoolIfLarge(block2(x));
  return logits(hidden(x.flatten(1)));  // no activation between the two linear layers, as Cai's code
}

DenseCorrVolNetworkImpl::DenseCorrVolNetworkImpl(const DenseCorrVolConfig& config_) : config(config_) {
  config.Check();
  backbone = register_module("backbone", ResUNetBackbone(config.backbone));
  const int size = config.backbone.FeatureSize(), channels = size * size;
  yaw_difference = register_module("yaw_difference", AngleClassificationHead(channels, size, config));
  pitch1 = register_module("pitch1", AngleClassificationHead(channels, size, config));
  pitch2 = register_module("pitch2", AngleClassificationHead(channels, size, config));
}

torch::Tensor DenseCorrVolNetworkImpl::forward(const torch::Tensor& images1, const torch::Tensor& images2) {
  const int64_t batch = images1.size(0);
  const torch::Tensor features = Embed(torch::cat({images1, images2}, 0));  // one Siamese pass
  return PairLogits(features.slice(0, 0, batch), features.slice(0, batch));
}

torch::Tensor DenseCorrVolNetworkImpl::Embed(const torch::Tensor& images) { return backbone(images); }

torch::Tensor DenseCorrVolNetworkImpl::PairLogits(const torch::Tensor& features1, const torch::Tensor& features2) {
  const int64_t batch = features1.size(0), channels = features1.size(1), size = features1.size(-1);
  const torch::Tensor f1 = features1.flatten(2), f2 = features2.flatten(2);
  // channel = image-2 pixel, spatial = image-1 pixel
  const torch::Tensor volume =
      torch::bmm(f2.transpose(1, 2), f1).div(std::sqrt(static_cast<double>(channels))).view({batch, -1, size, size});
  return torch::stack({yaw_difference(volume), pitch1(volume), pitch2(volume)}, 1);
}

}  // namespace colmapx
