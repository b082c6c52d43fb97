#include "model/rotation_estimator.h"

#include <stdexcept>

#include "model/network_input.h"
#include "model/quaternion_rows.h"
#include "model/rotation_weights.h"

namespace colmapx {

RotationEstimator::RotationEstimator(const std::string& weights_path, const std::string& expected_preset,
                                     Precision precision)
    : precision_(precision) {
  std::string preset;
  if (ReadWeightsSidecar(SidecarPath(weights_path)).is_densecorrvol) {
    LoadedDenseCorrVol loaded = LoadDenseCorrVolWeights(weights_path);
    densecorrvol_ = loaded.network;
    sidecar_ = loaded.sidecar;
    image_size_ = densecorrvol_->config.backbone.image_size;
    embedding_batch_dim_ = 0;
    preset = "densecorrvol-" + densecorrvol_->config.preset;
  } else {
    LoadedRotationNetwork loaded = LoadRotationWeights(weights_path, expected_preset);
    network_ = loaded.network;
    sidecar_ = loaded.sidecar;
    image_size_ = network_->config.image_size;
    embedding_batch_dim_ = 1;
    preset = network_->config.preset;
  }
  weights_id_ = preset + ":" + FileDigest(weights_path);
  if (precision_ == Precision::kBFloat16) {
    if (network_) {
      ToChannelsLast(*network_);
      network_->CastPairStagesTo(torch::kBFloat16);
    }
    if (densecorrvol_) ToChannelsLast(*densecorrvol_);
  }
}

bool RotationEstimator::UsesChannelsLast() const { return precision_ == Precision::kBFloat16; }

torch::Tensor RotationEstimator::Embed(const torch::Tensor& normalized_images) {
  const AutocastGuard autocast(precision_);
  const torch::Tensor images = InMemoryFormat(normalized_images, UsesChannelsLast());
  return network_ ? network_->Embed(images) : densecorrvol_->Embed(images);
}

torch::Tensor RotationEstimator::PairQuaternions(const torch::Tensor& embeddings1, const torch::Tensor& embeddings2) {
  const AutocastGuard autocast(precision_);
  if (network_) return network_->PairHead(embeddings1, embeddings2).to(torch::kFloat32).contiguous();
  return DecodeYawPitchBins(densecorrvol_->PairLogits(embeddings1, embeddings2).to(torch::kFloat32));
}

void RotationEstimator::AddImage(const std::string& key, const cv::Mat& crop_bgr) {
  if (HasImage(key)) return;
  if (crop_bgr.cols != image_size_ || crop_bgr.rows != image_size_ || crop_bgr.type() != CV_8UC3) {
    throw std::invalid_argument(key + ": the network takes " + std::to_string(image_size_) + "x" +
                                std::to_string(image_size_) + " 8-bit colour crops");
  }
  torch::NoGradGuard no_grad;
  embeddings_[key] = Embed(NormalizeForNetwork(RgbTensorFromImage(crop_bgr).unsqueeze(0)));
  ++num_embeddings_computed_;
}

std::vector<RotationEstimate> RotationEstimator::EstimatePairs(
    const std::vector<std::pair<std::string, std::string>>& pairs, int batch_size) {
  torch::NoGradGuard no_grad;
  std::vector<RotationEstimate> estimates;
  for (size_t start = 0; start < pairs.size(); start += batch_size) {
    const size_t end = std::min(pairs.size(), start + static_cast<size_t>(batch_size));
    std::vector<torch::Tensor> embeddings1, embeddings2;
    for (size_t k = start; k < end; ++k) {
      for (const std::string& key : {pairs[k].first, pairs[k].second}) {
        if (!HasImage(key)) throw std::invalid_argument(key + ": image not embedded (AddImage first)");
      }
      embeddings1.push_back(embeddings_.at(pairs[k].first));
      embeddings2.push_back(embeddings_.at(pairs[k].second));
    }
    const torch::Tensor e1 = torch::cat(embeddings1, embedding_batch_dim_);
    const torch::Tensor e2 = torch::cat(embeddings2, embedding_batch_dim_);
    const std::vector<QuaternionWxyz> forward = QuaternionsOfRows(PairQuaternions(e1, e2));
    const std::vector<QuaternionWxyz> backward = QuaternionsOfRows(PairQuaternions(e2, e1));
    for (size_t k = start; k < end; ++k) {
      const QuaternionWxyz q12 = CanonicalQuaternion(forward[k - start]);
      QuaternionWxyz q21_inverse = InverseQuaternion(CanonicalQuaternion(backward[k - start]));
      if (q12.dot(q21_inverse) < 0.0) q21_inverse = -q21_inverse;
      RotationEstimate estimate;
      estimate.cam2_from_cam1 = CanonicalQuaternion(q12 + q21_inverse);
      estimate.swap_disagreement_deg = GeodesicErrorDeg(q12, q21_inverse);
      estimate.sigma_deg = sidecar_.calibration.SigmaDeg(estimate.swap_disagreement_deg);
      estimates.push_back(estimate);
    }
  }
  return estimates;
}

}  // namespace colmapx
