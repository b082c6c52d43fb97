// Inference as the SfM side uses it: weights loaded once, each image embedded once (backbone, projection,
// positional encoding cached per image key), the pair head run per pair in batches. Every estimate comes
// with an uncertainty: the network is run in both orders, the estimate is the mean of f(I1, I2) and
// f(I2, I1)^-1, and sigma is calibrated from their disagreement (rotation_calibration.h).
// Takes either kind of weights: the cascaded-attention network's or the DenseCorrVol baseline's (embedding =
// its backbone features; pair head = correlation volume, heads and bin decoding), told by the sidecar.
// In bf16 the backbone runs under bf16 autocast with channels-last tensors (mixed_precision.h) and the
// cascade's pair stages in bf16 weights (RotationNetworkImpl::CastPairStagesTo); the outputs are fp32.
// When the sidecar names an overlap specialist (weights_sidecar.h), it is loaded beside, embeds every image
// too, and gives the estimate of each pair whose estimate here turns by at most its angle.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "common/rotation_conventions.h"
#include "model/crop_manhattan_frame.h"
#include "model/dense_correlation_network.h"
#include "model/mixed_precision.h"
#include "model/rotation_calibration.h"
#include "model/rotation_network.h"
#include "model/weights_sidecar.h"

namespace colmapx {

struct RotationEstimate {
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);  // COLMAP camera axes, w >= 0
  double sigma_deg = 0.0;                                      // per-axis standard deviation
  // The angle between f(I1, I2) and f(I2, I1)^-1; with the mirror ensemble, twice the root-mean-square
  // angle of its four members to their mean (which is that angle for two members).
  double swap_disagreement_deg = 0.0;
  bool from_overlap_specialist = false;
  // The network's estimate; cam2_from_cam1 differs from it where the Manhattan snap moved it.
  QuaternionWxyz network_cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);
  bool snapped_to_manhattan_frames = false;
};

class RotationEstimator {
 public:
  // Throws std::runtime_error (rotation_weights.h) for missing, truncated or wrong-preset weights.
  // `expected_preset` applies to cascaded-attention weights.
  explicit RotationEstimator(const std::string& weights_path, const std::string& expected_preset = "",
                             Precision precision = Precision::kFloat32);

  // The side of the square crops the network takes (90 deg FoV).
  int image_size() const { return image_size_; }
  // The field of view of those crops, from the weights' sidecar.
  double fov_deg() const { return sidecar_.fov_deg; }
  const nlohmann::json& sidecar() const { return sidecar_.json; }
  const SigmaCalibration& calibration() const { return sidecar_.calibration; }
  bool mirror_ensemble() const { return sidecar_.mirror_ensemble; }
  Precision precision() const { return precision_; }
  // "preset:digest" ("densecorrvol-preset:digest" for DenseCorrVol) of the weights file, the `source` of
  // the priors it writes; with an overlap specialist, "preset:digest+overlap:ITS_ID".
  const std::string& weights_id() const { return weights_id_; }

  // Embeds a network-ready crop (image_size() square, 8-bit BGR) under `key`, once.
  void AddImage(const std::string& key, const cv::Mat& crop_bgr);
  bool HasImage(const std::string& key) const { return embeddings_.count(key) > 0; }
  int64_t num_embeddings_computed() const { return num_embeddings_computed_; }
  void ClearImages();
  // From now on each crop's Manhattan frame is estimated too, and every estimate moves to the nearest
  // relative rotation the two crops' frames allow when that lies within `max_sigmas` of its sigma and
  // kMaxManhattanSnapDeg (crop_manhattan_frame.h); sigma stays the network's. Before the first AddImage.
  // Not for the bridger's candidate vote: a snapped estimate says no more than the network's about which
  // quarter turn is right, and says it as if it were certain (plugin/README.md).
  void EnableManhattanSnap(double max_sigmas);
  double manhattan_snap_max_sigmas() const { return manhattan_snap_max_sigmas_; }
  // The overlap specialist's estimator (its weights as RotationEstimator reads them), or nullptr.
  const RotationEstimator* overlap_specialist() const { return overlap_specialist_.get(); }

  // Both keys must have been added. Batches of `batch_size` pairs.
  std::vector<RotationEstimate> EstimatePairs(const std::vector<std::pair<std::string, std::string>>& pairs,
                                              int batch_size = 32);

 private:
  bool UsesChannelsLast() const;
  torch::Tensor Embed(const torch::Tensor& normalized_images);
  // (B, 4) cam2_from_cam1 quaternions of embeddings batched along embedding_batch_dim_.
  torch::Tensor PairQuaternions(const torch::Tensor& embeddings1, const torch::Tensor& embeddings2);
  // Appends to members[k - start] f(I1, I2) and f(I2, I1)^-1 of pairs[start, end) from `embeddings`,
  // mirrored back when they are the mirrored crops'.
  void AppendSwapMembers(const std::map<std::string, torch::Tensor>& embeddings,
                         const std::vector<std::pair<std::string, std::string>>& pairs, size_t start, size_t end,
                         bool mirrored, std::vector<std::vector<QuaternionWxyz>>* members);
  void LoadOverlapSpecialist(const std::string& weights_path);
  // Replaces the estimates that turn by at most the specialist's angle with the specialist's.
  void RouteToOverlapSpecialist(const std::vector<std::pair<std::string, std::string>>& pairs, int batch_size,
                                std::vector<RotationEstimate>* estimates);
  // EnableManhattanSnap's replacement of the estimates.
  void SnapToManhattanFrames(const std::vector<std::pair<std::string, std::string>>& pairs,
                             std::vector<RotationEstimate>* estimates) const;

  RotationNetwork network_{nullptr};           // cascaded-attention weights, or
  DenseCorrVolNetwork densecorrvol_{nullptr};  // DenseCorrVol weights
  int image_size_ = 0;
  int64_t embedding_batch_dim_ = 1;  // tokens are (N, B, D); DenseCorrVol features (B, C, F, F)
  WeightsSidecar sidecar_;
  std::string weights_id_;
  Precision precision_ = Precision::kFloat32;
  std::map<std::string, torch::Tensor> embeddings_;  // batch of one along embedding_batch_dim_
  std::map<std::string, torch::Tensor> mirrored_embeddings_;  // of the mirrored crops (mirror ensemble)
  int64_t num_embeddings_computed_ = 0;
  double manhattan_snap_max_sigmas_ = 0.0;                      // 0: no snap
  std::map<std::string, GroupManhattanFrame> manhattan_frames_;  // with the snap
  std::unique_ptr<RotationEstimator> overlap_specialist_;
};

}  // namespace colmapx
