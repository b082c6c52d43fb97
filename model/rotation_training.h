// Training a relative-rotation network on a pair manifest: Adam (lr 5e-4, betas 0.9 / 0.999, eps 1e-10),
// batch 20; checkpoints every N steps and resumes from the last one. The cascaded-attention network trains
// with the sign-invariant quaternion L2 loss (head "quaternion") or the yaw / pitch cross-entropies (head
// "yaw_pitch_bins"), the DenseCorrVol baseline with the latter, by the same loop (TrainableNetwork),
// optionally in bf16 with channels-last tensors (model/mixed_precision.h).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include "model/dense_correlation_network.h"
#include "model/pair_manifest.h"
#include "model/rotation_network.h"

namespace colmapx {

// Every pair's two crops in memory (uint8 RGB, compact) with the ground truth.
struct PairDataset {
  torch::Tensor images1, images2;  // (N, 3, S, S) uint8
  torch::Tensor cam2_from_cam1;    // (N, 4) float, w x y z
  torch::Tensor views_deg;         // (N, 4) float: yaw1, pitch1, yaw2, pitch2 of the crops
  std::vector<OverlapClass> overlap;

  int64_t size() const { return images1.defined() ? images1.size(0) : 0; }
  // Reads every crop (model/image_io.h errors name the file); crops must be image_size x image_size.
  static PairDataset FromPairs(const std::vector<PairRecord>& pairs, int image_size);
  PairDataset Subset(int64_t max_pairs) const;
};

struct TrainingOptions {
  int64_t steps = 1000;
  int batch_size = 20;
  double learning_rate = 5e-4;
  // The learning rate: a linear warm-up from 0 over warmup_steps, flat until decay_start_fraction of the
  // steps, then a linear decay to learning_rate * final_lr_fraction at the last step (1 keeps it constant,
  // the paper's setting; Cai et al. decay from about a quarter of the run). A function of the step only,
  // so resuming continues the same schedule.
  double final_lr_fraction = 1.0;
  int64_t warmup_steps = 0;
  double decay_start_fraction = 0.0;
  int64_t checkpoint_every = 500;
  int64_t validate_every = 500;
  int64_t log_every = 50;
  uint64_t seed = 1;
  // Each sample is presented in swapped order (images exchanged, ground truth inverted) with probability 1/2.
  bool swap_augmentation = true;
  // Each sample with both crops mirrored left-right with probability 1/2 (model/pair_augmentation.h).
  bool mirror_augmentation = false;
  // Each image independently: exposure x [0.6, 1.5], white balance x [0.85, 1.15] per channel, a 3x3 blur
  // with probability 1/4 and Gaussian noise up to 3 % of the range, so that real photographs look less
  // foreign than rendered crops. A function of (seed, step), as the batch order.
  bool appearance_augmentation = false;
  // "fp32", or "bf16": forward passes under bf16 autocast, weights, loss and Adam in fp32.
  std::string precision = "fp32";
  bool channels_last = false;  // convolution weights and input batches in channels-last memory format
  // Folder of last.pt (+ .json), last.optimizer.pt and log.csv; empty: no checkpoints. When it holds a
  // checkpoint, training resumes from its step.
  std::string checkpoint_dir;
  nlohmann::json sidecar;  // recorded in every checkpoint's sidecar (command, manifest digest)
  std::function<void(const std::string&)> log = [](const std::string&) {};

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct TrainingResult {
  int64_t first_step = 0;  // > 0 when resumed
  int64_t steps_done = 0;
  double last_train_loss = 0.0;
};

// What the training loop needs of a network. Images are ImageNet-normalized (B, 3, S, S) batches.
class TrainableNetwork {
 public:
  virtual ~TrainableNetwork() = default;
  virtual torch::nn::Module& Module() = 0;
  virtual torch::Tensor Loss(const torch::Tensor& images1, const torch::Tensor& images2,
                             const torch::Tensor& cam2_from_cam1, const torch::Tensor& views_deg) = 0;
  virtual torch::Tensor Predict(const torch::Tensor& images1, const torch::Tensor& images2) = 0;  // (B, 4)
  // Weights file + sidecar (model/rotation_weights.h); LoadCheckpoint restores only the parameters.
  virtual void Save(const std::string& weights_path, const nlohmann::json& sidecar) = 0;
  virtual void LoadCheckpoint(const std::string& weights_path) = 0;
  // Appended to each validation line of the training log: what else the network can say about `val`.
  virtual std::string ValidationDiagnostics(const PairDataset& /*val*/) { return ""; }
};

// What both trainees share: the network holder, its module and checkpoint parameters.
template <typename Network>
class NetworkTrainee : public TrainableNetwork {
 public:
  explicit NetworkTrainee(Network network) : network_(std::move(network)) {}
  torch::nn::Module& Module() override { return *network_; }
  void LoadCheckpoint(const std::string& weights_path) override { torch::load(network_, weights_path); }

 protected:
  Network network_;
};

// The cascaded-attention network: the sign-invariant quaternion L2 loss, or the bins head's cross-entropies
// (YawPitchBinsLoss with `bin_label_sigma_deg`). Without `none_pairs_train_matching`, the None pairs of a
// batch (by their true angle) train everything after Decoder-0 but not the matching before it
// (RotationNetworkImpl::PairOutput).
class CascadedAttentionTrainee : public NetworkTrainee<RotationNetwork> {
 public:
  explicit CascadedAttentionTrainee(RotationNetwork network, bool none_pairs_train_matching = true,
                                    double bin_label_sigma_deg = 0)
      : NetworkTrainee(std::move(network)),
        none_pairs_train_matching_(none_pairs_train_matching),
        bin_label_sigma_deg_(bin_label_sigma_deg) {}
  torch::Tensor Loss(const torch::Tensor& images1, const torch::Tensor& images2, const torch::Tensor& cam2_from_cam1,
                     const torch::Tensor& views_deg) override;
  torch::Tensor Predict(const torch::Tensor& images1, const torch::Tensor& images2) override;
  void Save(const std::string& weights_path, const nlohmann::json& sidecar) override;
  // Whether the cross-image attention finds corresponding tokens (model/attention_correspondence.h), on
  // the overlapping validation pairs.
  std::string ValidationDiagnostics(const PairDataset& val) override;

 private:
  bool none_pairs_train_matching_;
  double bin_label_sigma_deg_;
};

// (B) bool: which of the quaternions (B, 4) turn by more than the None class's least angle.
torch::Tensor IsNoneOverlap(const torch::Tensor& cam2_from_cam1);

// The DenseCorrVol baseline: three angle cross-entropies on the views (YawPitchBinsLoss), bin decoding.
class DenseCorrVolTrainee : public NetworkTrainee<DenseCorrVolNetwork> {
 public:
  explicit DenseCorrVolTrainee(DenseCorrVolNetwork network, double bin_label_sigma_deg = 0)
      : NetworkTrainee(std::move(network)), bin_label_sigma_deg_(bin_label_sigma_deg) {}
  torch::Tensor Loss(const torch::Tensor& images1, const torch::Tensor& images2, const torch::Tensor& cam2_from_cam1,
                     const torch::Tensor& views_deg) override;
  torch::Tensor Predict(const torch::Tensor& images1, const torch::Tensor& images2) override;
  void Save(const std::string& weights_path, const nlohmann::json& sidecar) override;

 private:
  double bin_label_sigma_deg_;
};

// Trains `network` in place. The batch order is a function of (seed, epoch), so a resumed run sees the
// same batches as an uninterrupted one. Swap augmentation exchanges the images, inverts the ground truth
// and exchanges the views.
TrainingResult TrainNetwork(TrainableNetwork& network, const PairDataset& train, const PairDataset& val,
                            const TrainingOptions& options);
TrainingResult TrainRotationNetwork(RotationNetwork& network, const PairDataset& train, const PairDataset& val,
                                    const TrainingOptions& options);

// The learning rate of `step` (TrainingOptions: warm-up, flat, linear decay).
double LearningRateAt(const TrainingOptions& options, int64_t step);

// Eval-mode predictions (B, 4) of every pair, in batches.
torch::Tensor PredictPairs(TrainableNetwork& network, const PairDataset& data, int batch_size = 32);
torch::Tensor PredictPairs(RotationNetwork& network, const PairDataset& data, int batch_size = 32);

// Geodesic errors in degrees of predicted quaternions (N, 4) against the dataset's ground truth.
std::vector<double> GeodesicErrorsDeg(const torch::Tensor& predicted, const torch::Tensor& ground_truth);

}  // namespace colmapx
