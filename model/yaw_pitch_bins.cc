#include "model/yaw_pitch_bins.h"

#include "model/panorama_pairs.h"

namespace colmapx {

namespace {

// (B, 3) angles in degrees (yaw2 - yaw1 wrapped to [-180, 180), pitch1, pitch2) of views (B, 4).
torch::Tensor HeadAnglesDeg(const torch::Tensor& views_deg) {
  const torch::Tensor v = views_deg.to(torch::kDouble);
  const torch::Tensor yaw_difference = torch::remainder(v.select(1, 2) - v.select(1, 0) + 180.0, 360.0) - 180.0;
  return torch::stack({yaw_difference, v.select(1, 1), v.select(1, 3)}, 1);
}

// (B, 3, bins) circular Gaussians of width sigma_deg about each angle, over the bin centres; rows sum to 1.
torch::Tensor GaussianBinTargets(const torch::Tensor& angles_deg, int64_t bins, double sigma_deg) {
  const torch::Tensor centres = (torch::arange(bins, torch::kDouble) + 0.5) * (360.0 / bins) - 180.0;
  const torch::Tensor offsets =
      torch::remainder(centres.view({1, 1, -1}) - angles_deg.unsqueeze(2) + 180.0, 360.0) - 180.0;
  const torch::Tensor weights = torch::exp(-0.5 * (offsets / sigma_deg).pow(2));
  return weights / weights.sum(2, /*keepdim=*/true);
}

}  // namespace

torch::Tensor YawPitchBinLabels(const torch::Tensor& views_deg, int bins) {
  return torch::remainder(torch::floor((HeadAnglesDeg(views_deg) + 180.0) * (bins / 360.0)), bins).to(torch::kLong);
}

torch::Tensor YawPitchBinsLoss(const torch::Tensor& logits, const torch::Tensor& views_deg, double label_sigma_deg) {
  const int64_t bins = logits.size(2);
  const torch::Tensor scores = logits.to(torch::kFloat32);
  if (label_sigma_deg > 0) {
    const torch::Tensor targets =
        GaussianBinTargets(HeadAnglesDeg(views_deg), bins, label_sigma_deg).to(torch::kFloat32);
    return -(targets * torch::log_softmax(scores, 2)).sum(2).mean() * 3.0;
  }
  const torch::Tensor labels = YawPitchBinLabels(views_deg, static_cast<int>(bins));
  return torch::nn::functional::cross_entropy(scores.reshape({-1, bins}), labels.reshape({-1})) * 3.0;
}

torch::Tensor DecodeYawPitchAnglesDeg(const torch::Tensor& logits) {
  const int64_t bins = logits.size(2);
  const torch::Tensor scores = logits.detach().to(torch::kDouble);
  const torch::Tensor best = scores.argmax(2, /*keepdim=*/true);  // (B, 3, 1)
  const torch::Tensor offsets =
      torch::arange(-kYawPitchRefinementHalfWindow, kYawPitchRefinementHalfWindow + 1, torch::kLong);
  const torch::Tensor window = torch::remainder(best + offsets.view({1, 1, -1}), bins);
  const torch::Tensor weights = torch::softmax(scores.gather(2, window), 2);
  const torch::Tensor refined = best.squeeze(2).to(torch::kDouble) + (weights * offsets.to(torch::kDouble)).sum(2);
  return (refined + 0.5) * (360.0 / bins) - 180.0;
}

torch::Tensor DecodeYawPitchBins(const torch::Tensor& logits) {
  const torch::Tensor angles = DecodeYawPitchAnglesDeg(logits);
  const auto a = angles.accessor<double, 2>();
  torch::Tensor quaternions = torch::empty({logits.size(0), 4}, torch::kFloat32);
  for (int64_t k = 0; k < logits.size(0); ++k) {
    const QuaternionWxyz q = CropPairRotation(CropView{0.0, a[k][1]}, CropView{a[k][0], a[k][2]});
    for (int c = 0; c < 4; ++c) quaternions[k][c] = static_cast<float>(q(c));
  }
  return quaternions;
}

}  // namespace colmapx
