#include "model/rotation_estimator.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "common/rotation_mean.h"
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
  if (sidecar_.overlap_specialist) LoadOverlapSpecialist(weights_path);
}

void RotationEstimator::LoadOverlapSpecialist(const std::string& weights_path) {
  const std::string sidecar_path = SidecarPath(weights_path);
  const std::string path = OverlapSpecialistPath(weights_path, *sidecar_.overlap_specialist);
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(sidecar_path + ": overlap_specialist.weights " + path + " is missing");
  }
  if (ReadWeightsSidecar(SidecarPath(path)).overlap_specialist) {
    throw std::runtime_error(sidecar_path + ": the overlap specialist " + path + " names a specialist of its own");
  }
  overlap_specialist_ = std::make_unique<RotationEstimator>(path, "", precision_);
  if (overlap_specialist_->image_size() != image_size_ || overlap_specialist_->fov_deg() != fov_deg()) {
    throw std::runtime_error(sidecar_path + ": the overlap specialist " + path + " takes other crops (" +
                             std::to_string(overlap_specialist_->image_size()) + " px, " +
                             std::to_string(overlap_specialist_->fov_deg()) + " deg) than these weights");
  }
  weights_id_ += "+overlap:" + overlap_specialist_->weights_id();
}

void RotationEstimator::EnableManhattanSnap(double max_sigmas) {
  if (!(max_sigmas > 0.0 && std::isfinite(max_sigmas))) {
    throw std::invalid_argument("the Manhattan snap's max_sigmas must be a number > 0");
  }
  if (!embeddings_.empty()) throw std::logic_error("EnableManhattanSnap before the first AddImage");
  manhattan_snap_max_sigmas_ = max_sigmas;
}

void RotationEstimator::ClearImages() {
  embeddings_.clear();
  mirrored_embeddings_.clear();
  manhattan_frames_.clear();
  if (overlap_specialist_) overlap_specialist_->ClearImages();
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
  if (sidecar_.mirror_ensemble) {
    cv::Mat mirrored;
    cv::flip(crop_bgr, mirrored, /*flipCode=*/1);
    mirrored_embeddings_[key] = Embed(NormalizeForNetwork(RgbTensorFromImage(mirrored).unsqueeze(0)));
  }
  ++num_embeddings_computed_;
  if (manhattan_snap_max_sigmas_ > 0) {
    manhattan_frames_[key] = CropManhattanFrame(crop_bgr, fov_deg(), CropManhattanFrameOptions());
  }
  if (overlap_specialist_) overlap_specialist_->AddImage(key, crop_bgr);
}

void RotationEstimator::AppendSwapMembers(const std::map<std::string, torch::Tensor>& embeddings,
                                          const std::vector<std::pair<std::string, std::string>>& pairs,
                                          size_t start, size_t end, bool mirrored,
                                          std::vector<std::vector<QuaternionWxyz>>* members) {
  std::vector<torch::Tensor> embeddings1, embeddings2;
  for (size_t k = start; k < end; ++k) {
    embeddings1.push_back(embeddings.at(pairs[k].first));
    embeddings2.push_back(embeddings.at(pairs[k].second));
  }
  const torch::Tensor e1 = torch::cat(embeddings1, embedding_batch_dim_);
  const torch::Tensor e2 = torch::cat(embeddings2, embedding_batch_dim_);
  const std::vector<QuaternionWxyz> forward = QuaternionsOfRows(PairQuaternions(e1, e2));
  const std::vector<QuaternionWxyz> backward = QuaternionsOfRows(PairQuaternions(e2, e1));
  for (size_t k = start; k < end; ++k) {
    for (const QuaternionWxyz& member : {forward[k - start], InverseQuaternion(backward[k - start])}) {
      (*members)[k - start].push_back(mirrored ? MirroredPairRotation(member) : member);
    }
  }
}

std::vector<RotationEstimate> RotationEstimator::EstimatePairs(
    const std::vector<std::pair<std::string, std::string>>& pairs, int batch_size) {
  torch::NoGradGuard no_grad;
  std::vector<RotationEstimate> estimates;
  for (size_t start = 0; start < pairs.size(); start += batch_size) {
    const size_t end = std::min(pairs.size(), start + static_cast<size_t>(batch_size));
    for (size_t k = start; k < end; ++k) {
      for (const std::string& key : {pairs[k].first, pairs[k].second}) {
        if (!HasImage(key)) throw std::invalid_argument(key + ": image not embedded (AddImage first)");
      }
    }
    std::vector<std::vector<QuaternionWxyz>> members(end - start);
    AppendSwapMembers(embeddings_, pairs, start, end, /*mirrored=*/false, &members);
    if (sidecar_.mirror_ensemble) AppendSwapMembers(mirrored_embeddings_, pairs, start, end, true, &members);
    for (const std::vector<QuaternionWxyz>& pair_members : members) {
      const QuaternionWxyz mean = MeanRotationQuaternion(pair_members);
      RotationEstimate estimate;
      estimate.cam2_from_cam1 = mean;
      estimate.swap_disagreement_deg = 2.0 * RootMeanSquareAngleDeg(pair_members, mean);
      estimate.sigma_deg = sidecar_.calibration.SigmaDeg(estimate.swap_disagreement_deg);
      estimates.push_back(estimate);
    }
  }
  if (overlap_specialist_) RouteToOverlapSpecialist(pairs, batch_size, &estimates);
  for (RotationEstimate& estimate : estimates) estimate.network_cam2_from_cam1 = estimate.cam2_from_cam1;
  if (manhattan_snap_max_sigmas_ > 0) SnapToManhattanFrames(pairs, &estimates);
  return estimates;
}

void RotationEstimator::SnapToManhattanFrames(const std::vector<std::pair<std::string, std::string>>& pairs,
                                              std::vector<RotationEstimate>* estimates) const {
  for (size_t k = 0; k < pairs.size(); ++k) {
    RotationEstimate& estimate = (*estimates)[k];
    const std::optional<ManhattanSnap> snap =
        colmapx::SnapToManhattanFrames(RotationMatrixFromQuaternion(estimate.cam2_from_cam1),
                                       manhattan_frames_.at(pairs[k].first), manhattan_frames_.at(pairs[k].second));
    if (!snap || snap->angle_to_estimate_deg > std::min(kMaxManhattanSnapDeg,
                                                         manhattan_snap_max_sigmas_ * estimate.sigma_deg)) {
      continue;
    }
    estimate.cam2_from_cam1 = QuaternionFromRotationMatrix(snap->cam2_from_cam1);
    estimate.snapped_to_manhattan_frames = true;
  }
}

void RotationEstimator::RouteToOverlapSpecialist(const std::vector<std::pair<std::string, std::string>>& pairs,
                                                 int batch_size, std::vector<RotationEstimate>* estimates) {
  const double max_angle_deg = sidecar_.overlap_specialist->max_predicted_angle_deg;
  std::vector<size_t> routed;
  std::vector<std::pair<std::string, std::string>> routed_pairs;
  for (size_t k = 0; k < pairs.size(); ++k) {
    if (RotationAngleDeg(RotationMatrixFromQuaternion((*estimates)[k].cam2_from_cam1)) <= max_angle_deg) {
      routed.push_back(k);
      routed_pairs.push_back(pairs[k]);
    }
  }
  if (routed.empty()) return;
  const std::vector<RotationEstimate> specialist = overlap_specialist_->EstimatePairs(routed_pairs, batch_size);
  for (size_t r = 0; r < routed.size(); ++r) {
    (*estimates)[routed[r]] = specialist[r];
    (*estimates)[routed[r]].from_overlap_specialist = true;
  }
}

}  // namespace colmapx
