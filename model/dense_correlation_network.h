// DenseCorrVol (Cai et al., "Extreme Rotation Estimation using Dense Correlation Volumes", CVPR 2021), the
// baseline of the cascaded-attention paper: the same Siamese ResUNet (C = 32) -> 4-D correlation volume
// laid out as (image-2 pixel) channels x (image-1 pixel) spatial -> three independent classification heads
// of 360 one-degree bins for (yaw2 - yaw1, pitch1, pitch2) -> cross-entropy. Decoding takes each head's
// most likely bin refined within its neighbours (Cai's code takes the lower edge, a 0.5 deg bias) and composes the crop
// rotations: R = CamFromWorld(dyaw, pitch2) CamFromWorld(0, pitch1)^T (model/yaw_pitch_bins.h).
#pragma once

#include <torch/torch.h>

#include "model/dense_correlation_config.h"
#include "model/resunet_backbone.h"
#include "model/yaw_pitch_bins.h"

namespace colmapx {

struct AngleClassificationHeadImpl : torch::nn::Module {
  AngleClassificationHeadImpl(int volume_channels, int volume_size, const DenseCorrVolConfig& config);
  torch::Tensor forward(const torch::Tensor& volume);  // (B, F^2, F, F) -> (B, bins) logits

  PreActBottleneck block1{nullptr}, block2{nullptr};
  torch::nn::Linear hidden{nullptr}, logits{nullptr};
};
TORCH_MODULE(AngleClassificationHead);

struct DenseCorrVolNetworkImpl : torch::nn::Module {
  explicit DenseCorrVolNetworkImpl(const DenseCorrVolConfig& config);
  // ImageNet-normalized (B, 3, S, S) pairs -> (B, 3, bins) logits of (yaw2 - yaw1, pitch1, pitch2).
  torch::Tensor forward(const torch::Tensor& images1, const torch::Tensor& images2);
  // The Siamese backbone per image, reusable for every pair: (B, 3, S, S) -> (B, C, F, F).
  torch::Tensor Embed(const torch::Tensor& images);
  // The correlation volume and the three heads on two images' features -> (B, 3, bins) logits.
  torch::Tensor PairLogits(const torch::Tensor& features1, const torch::Tensor& features2);

  DenseCorrVolConfig config;
  ResUNetBackbone backbone{nullptr};
  AngleClassificationHead yaw_difference{nullptr}, pitch1{nullptr}, pitch2{nullptr};
};
TORCH_MODULE(DenseCorrVolNetwork);

}  // namespace colmapx
