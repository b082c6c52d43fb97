// The rotation_model_trainer command's job: one training stage of the cascaded-attention network or the
// DenseCorrVol baseline on pair manifests, with checkpoints; the same call again resumes from the last one.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/pair_manifest.h"
#include "model/resunet_backbone.h"
#include "model/rotation_training.h"

namespace colmapx {

struct TrainingRunOptions {
  std::string architecture = "cascaded_attention";  // or "densecorrvol"
  // "paper" or "compact"; cascaded_attention also takes overrides, e.g. "compact:model_dim=64".
  std::string preset = "compact";
  std::string val_manifest;             // pairs.csv, or several separated by commas; empty: no validation
  std::string checkpoint_path;          // empty: OUTPUT_PATH.checkpoints
  std::string overlap_classes = "all";  // or a comma-separated subset, e.g. "Large,Small"
  // The share of None pairs among the training pairs: None pairs are left out (a random subset, a function
  // of the seed) until they are this fraction; -1 keeps the manifests' mix. It cannot add None pairs.
  double none_share = -1.0;
  // cascaded_attention: false lets None pairs train everything after Decoder-0 but not the matching before
  // it (CascadedAttentionTrainee).
  bool none_pairs_train_matching = true;
  // Yaw/pitch bins heads (DenseCorrVol, the cascade's yaw_pitch_bins): > 0 trains on circular Gaussian
  // targets of this width instead of one-hot bins (YawPitchBinsLoss).
  double bin_label_sigma_deg = 0;
  std::string init_weights;  // start from these weights (same architecture)
  // Start the backbone from these weights' (either architecture) where tensor names and shapes match.
  std::string init_backbone_weights;
  int max_val_pairs = 300;
  int seed = 1;
  int num_threads = 2;  // LibTorch threads; <= 0: all
  TrainingOptions training;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// The pairs of every comma-separated manifest, concatenated.
std::vector<PairRecord> ReadPairManifests(const std::string& comma_separated_paths);

// The pairs of the named overlap classes ("all" or empty: every pair).
std::vector<PairRecord> KeepOverlapClasses(std::vector<PairRecord> pairs, const std::string& comma_separated_names);

// `pairs` with None pairs left out, a random subset chosen by `seed`, until they are at most `share` of
// them; the other pairs and the order of those kept are unchanged. share < 0: `pairs` as they are.
std::vector<PairRecord> LimitNoneShare(std::vector<PairRecord> pairs, double share, uint64_t seed);

// A network to train and its starting point.
struct Trainee {
  std::unique_ptr<TrainableNetwork> network;
  int image_size = 0;
  nlohmann::json init_sidecar;  // of TrainingRunOptions::init_weights; null without
};

// Throws std::invalid_argument for an unknown architecture or preset, or backbone weights that share no
// tensor with the network's backbone; std::runtime_error naming a bad weights file.
Trainee MakeTrainee(const TrainingRunOptions& options);

// Trains and writes OUTPUT_PATH (+ .json sidecar recording `command_line` and every earlier stage of
// init_weights). Throws std::runtime_error naming a bad file.
TrainingResult RunTrainingStage(const std::string& train_manifest, const std::string& output_path,
                                const std::string& command_line, const TrainingRunOptions& options);

}  // namespace colmapx
