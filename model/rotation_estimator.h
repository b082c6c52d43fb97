// Inference as the SfM side uses it: weights loaded once, each image embedded once (backbone, projection,
// positional encoding cached per image key), the pair head run per pair in batches. Every estimate comes
// with an uncertainty: the network is run in both orders, the estimate is the mean of f(I1, I2) and
// f(I2, I1)^-1, and sigma is calibrated from their disagreement (rotation_calibration.h).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "model/rotation_calibration.h"
#include "model/rotation_network.h"
#include "priors/rotation_conventions.h"

namespace colmapx {

struct RotationEstimate {
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);  // COLMAP camera axes, w >= 0
  double sigma_deg = 0.0;                                       // per-axis standard deviation
  double swap_disagreement_deg = 0.0;                           // angle between f(I1, I2) and f(I2, I1)^-1
};

class RotationEstimator {
 public:
  // Throws std::runtime_error (rotation_weights.h) for missing, truncated or wrong-preset weights.
  explicit RotationEstimator(const std::string& weights_path, const std::string& expected_preset = "");

  const RotationNetworkConfig& config() const { return network_->config; }
  const nlohmann::json& sidecar() const { return sidecar_; }
  // "preset:digest" of the weights file, the `source` of the priors it writes.
  const std::string& weights_id() const { return weights_id_; }

  // Embeds a network-ready crop (config().image_size square, 8-bit BGR) under `key`, once.
  void AddImage(const std::string& key, const cv::Mat& crop_bgr);
  bool HasImage(const std::string& key) const { return embeddings_.count(key) > 0; }
  int64_t num_embeddings_computed() const { return num_embeddings_computed_; }
  void ClearImages() { embeddings_.clear(); }

  // Both keys must have been added. Batches of `batch_size` pairs.
  std::vector<RotationEstimate> EstimatePairs(const std::vector<std::pair<std::string, std::string>>& pairs,
                                              int batch_size = 32);

 private:
  RotationNetwork network_{nullptr};
  nlohmann::json sidecar_;
  std::string weights_id_;
  SigmaCalibration calibration_;
  std::map<std::string, torch::Tensor> embeddings_;  // (N, 1, D)
  int64_t num_embeddings_computed_ = 0;
};

}  // namespace colmapx
