#include "model/resunet_backbone.h"

namespace colmapx {
namespace {

namespace F = torch::nn::functional;

torch::nn::Conv2d Conv(int in, int out, int kernel, int stride, bool bias) {
  return torch::nn::Conv2d(
      torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding((kernel - 1) / 2).bias(bias));
}

torch::nn::Sequential Stage(int in_channels, int planes, int blocks, int stride) {
  torch::nn::Sequential stage;
  for (int k = 0; k < blocks; ++k) {
    stage->push_back(PreActBottleneck(k == 0 ? in_channels : 4 * planes, planes, k == 0 ? stride : 1));
  }
  return stage;
}

torch::Tensor UpsampleTwice(const torch::Tensor& x) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .scale_factor(std::vector<double>{2.0, 2.0})
                               .mode(torch::kBilinear)
                               .align_corners(true));
}

}  // namespace

PreActBottleneckImpl::PreActBottleneckImpl(int in_channels, int planes, int stride) {
  bn1 = register_module("bn1", torch::nn::BatchNorm2d(in_channels));
  conv1 = register_module("conv1", Conv(in_channels, planes, 1, 1, false));
  bn2 = register_module("bn2", torch::nn::BatchNorm2d(planes));
  conv2 = register_module("conv2", Conv(planes, planes, 3, stride, false));
  bn3 = register_module("bn3", torch::nn::BatchNorm2d(planes));
  conv3 = register_module("conv3", Conv(planes, 4 * planes, 1, 1, false));
  if (stride != 1 || in_channels != 4 * planes) {
    shortcut = register_module("shortcut", Conv(in_channels, 4 * planes, 1, stride, false));
  }
}

torch::Tensor PreActBottleneckImpl::forward(const torch::Tensor& x) {
  const torch::Tensor a = torch::relu(bn1(x));
  const torch::Tensor skip = shortcut ? shortcut(a) : x;
  torch::Tensor h = conv1(a);
  h = conv2(torch::relu(bn2(h)));
  h = conv3(torch::relu(bn3(h)));
  return h + skip;
}

ConvBnEluImpl::ConvBnEluImpl(int in_channels, int out_channels, int kernel_size) {
  conv = register_module("conv", Conv(in_channels, out_channels, kernel_size, 1, true));
  bn = register_module("bn", torch::nn::BatchNorm2d(out_channels));
}

torch::Tensor ConvBnEluImpl::forward(const torch::Tensor& x) { return torch::elu(bn(conv(x))); }

ResUNetBackboneImpl::ResUNetBackboneImpl(const RotationNetworkConfig& config) {
  const auto& planes = config.stage_planes;
  stem = register_module("stem", Conv(3, config.stem_channels, 7, 2, false));
  stem_bn = register_module("stem_bn", torch::nn::BatchNorm2d(config.stem_channels));
  stage1 = register_module("stage1", Stage(config.stem_channels, planes[0], config.stage_blocks[0], 1));
  stage2 = register_module("stage2", Stage(4 * planes[0], planes[1], config.stage_blocks[1], 2));
  stage3 = register_module("stage3", Stage(4 * planes[1], planes[2], config.stage_blocks[2], 2));
  // Back up to stride 4 (Cai: 1024 -> 512 -> 256 channels), or fewer stages for coarser tokens.
  int channels = 4 * planes[2];
  if (config.upsampling_stages >= 1) {
    upconv4 = register_module("upconv4", ConvBnElu(channels, 4 * planes[1], 3));
    iconv4 = register_module("iconv4", ConvBnElu(4 * planes[1], 4 * planes[1], 3));
    channels = 4 * planes[1];
  }
  if (config.upsampling_stages >= 2) {
    upconv3 = register_module("upconv3", ConvBnElu(channels, 4 * planes[0], 3));
    iconv3 = register_module("iconv3", ConvBnElu(4 * planes[0], 4 * planes[0], 3));
    channels = 4 * planes[0];
  }
  outconv = register_module("outconv", ConvBnElu(channels, config.feature_channels, 1));
}

torch::Tensor ResUNetBackboneImpl::forward(const torch::Tensor& images) {
  torch::Tensor x = torch::max_pool2d(torch::relu(stem_bn(stem(images))), 3, 2, 1);
  x = stage3->forward(stage2->forward(stage1->forward(x)));
  if (upconv4) x = iconv4(upconv4(UpsampleTwice(x)));
  if (upconv3) x = iconv3(upconv3(UpsampleTwice(x)));
  return outconv(x);
}

}  // namespace colmapx
