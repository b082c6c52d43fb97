// Rotation priors from the network for image pairs of a COLMAP database: a pair list (prior_pair_selector's),
// or the selection computed from the sparse models. Every estimate goes into the rotation_priors table in
// one transaction, with the weights' id as source; each image is embedded once, each pair (in either
// order) estimated once. Running it again with the same weights writes the same rows with the same values.
// A stored prior from any other source (imported, surveyed) is more trusted than the network's and is
// kept unless `overwrite`. Split over jobs (priors/prior_shards.h), each job estimates one contiguous shard
// of the run's pairs and writes them into its shard folder under `output_path`, leaving the database as it
// is; rotation_prior_importer merges the shard folders in one transaction.
#pragma once

#include <string>

#include "common/defaults.h"
#include "plugin/sfm/prior_pair_selection.h"

namespace colmapx {

struct RotationPriorEstimationOptions {
  std::string weights;     // empty: the shipped weights
  int batch_size = 32;     // pairs per forward pass
  int num_threads = 2;     // LibTorch threads; <= 0: all
  bool overwrite = false;  // replace stored priors of other sources too
  std::string precision = "fp32";  // the network's inference: fp32, or bf16 (model/mixed_precision.h)
  int num_shards = 1;      // jobs the run's pairs are split over
  int shard_index = 0;     // this job's shard, in [0, num_shards)
  std::string output_path;  // non-empty: write the shard folder here instead of the database (required for
                            // num_shards > 1)

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct RotationPriorEstimationSummary {
  size_t num_priors = 0;               // 0 when no pair needs a prior: the database is then unchanged
  size_t num_pairs_of_run = 0;         // every shard's pairs together
  std::string shard_folder;            // where the priors went when written as a shard
  std::string source;                  // "rotation_network:PRESET:DIGEST"
  size_t num_duplicate_pairs = 0;      // given more than once (either order): estimated once
  size_t num_kept_trusted_priors = 0;  // pairs whose stored prior of another source was kept
};

// `pairs_path` empty: the pairs SelectPriorPairs picks from the models under `models_path`. Validates every
// name and reads every image before the database is written. Throws std::runtime_error naming the bad file.
RotationPriorEstimationSummary EstimateRotationPriors(const std::string& database_path, const std::string& image_path,
                                                      const std::string& models_path, const std::string& pairs_path,
                                                      const PriorPairSelectionOptions& selection,
                                                      const RotationPriorEstimationOptions& options);

}  // namespace colmapx
