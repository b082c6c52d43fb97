#include "plugin/sfm/rotation_prior_estimation.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <stdexcept>

#include <torch/torch.h>

#include "base/database.h"
#include "common/file_checks.h"
#include "common/option_checks.h"
#include "common/threads.h"
#include "common/units.h"
#include "model/image_io.h"
#include "model/mixed_precision.h"
#include "model/network_input.h"
#include "model/rotation_estimator.h"
#include "model/shipped_weights.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/sparse_models.h"
#include "priors/image_pair_list.h"
#include "priors/prior_shards.h"
#include "priors/prior_validation.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

using NamedPairs = std::vector<std::pair<std::string, std::string>>;

NamedPairs PairsToEstimate(const std::string& database_path, const std::string& models_path,
                           const std::string& pairs_path, const PriorPairSelectionOptions& selection) {
  if (!pairs_path.empty()) return ReadImagePairList(pairs_path);
  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);
  NamedPairs named_pairs;
  for (const PriorPairCandidate& c :
       SelectPriorPairs(database_path, ReadModelsOfDatabase(models_path, names, database_path), selection)) {
    named_pairs.emplace_back(names.at(c.image_id1), names.at(c.image_id2));
  }
  return named_pairs;
}

// Embeds every image of the pairs (cropped to the network's field of view with its camera's focal length)
// and returns the pairs' image ids; throws before anything is written when a name is unknown.
std::vector<std::pair<colmap::image_t, colmap::image_t>> EmbedImagesOfPairs(
    const NamedPairs& named_pairs, const colmap::Database& database, const std::string& database_path,
    const std::string& image_path, const std::string& names_source, RotationEstimator* estimator) {
  std::vector<std::pair<colmap::image_t, colmap::image_t>> ids;
  for (const auto& [name1, name2] : named_pairs) {
    for (const std::string& name : {name1, name2}) {
      if (!database.ExistsImageWithName(name)) {
        throw std::runtime_error(names_source + ": image " + name + " is not in " + database_path);
      }
      if (estimator->HasImage(name)) continue;
      const colmap::Image image = database.ReadImageWithName(name);
      const colmap::Camera camera = database.ReadCamera(image.CameraId());
      const cv::Mat pixels = ReadColorImage((fs::path(image_path) / name).string());
      estimator->AddImage(name, NetworkCropOfImage(pixels, estimator->image_size(), estimator->fov_deg(),
                                                   camera.MeanFocalLength() * pixels.cols / camera.Width()));
    }
    ids.emplace_back(database.ReadImageWithName(name1).ImageId(), database.ReadImageWithName(name2).ImageId());
    if (ids.back().first == ids.back().second) throw std::runtime_error("a pair joins " + name1 + " to itself");
  }
  return ids;
}

// Each pair once (the first order given); pairs whose stored prior came from another source dropped
// unless `overwrite`.
NamedPairs PairsToWrite(const NamedPairs& named_pairs, const colmap::Database& database, bool overwrite,
                        RotationPriorEstimationSummary* summary) {
  std::set<std::pair<std::string, std::string>> seen;
  NamedPairs kept;
  for (const auto& [name1, name2] : named_pairs) {
    if (!seen.insert(std::minmax(name1, name2)).second) {
      ++summary->num_duplicate_pairs;
      continue;
    }
    if (!overwrite && database.ExistsImageWithName(name1) && database.ExistsImageWithName(name2)) {
      const colmap::image_t id1 = database.ReadImageWithName(name1).ImageId();
      const colmap::image_t id2 = database.ReadImageWithName(name2).ImageId();
      if (id1 != id2 && database.ExistsRotationPrior(id1, id2) &&
          database.ReadRotationPrior(id1, id2).source.rfind(kNetworkPriorSourcePrefix, 0) != 0) {
        ++summary->num_kept_trusted_priors;
        continue;
      }
    }
    kept.emplace_back(name1, name2);
  }
  return kept;
}

// This job's shard folder under options.output_path (priors/prior_shards.h), in place of the database.
std::string WriteShardFolder(const NamedPairs& pairs_of_run, const NamedPairs& shard_pairs,
                             const std::vector<colmap::RotationPrior>& priors,
                             const RotationPriorEstimationOptions& options) {
  std::vector<NamedRotationPrior> named;
  for (size_t k = 0; k < priors.size(); ++k) {
    NamedRotationPrior prior;
    prior.image_name1 = shard_pairs[k].first;
    prior.image_name2 = shard_pairs[k].second;
    prior.cam2_from_cam1 = priors[k].qvec;
    prior.sigma_rad = priors[k].sigma;
    prior.score = priors[k].score;
    prior.source = priors[k].source;
    named.push_back(prior);
  }
  const PriorShardInfo info{options.shard_index, options.num_shards, pairs_of_run.size(), PairListDigest(pairs_of_run)};
  return WritePriorShard(options.output_path, info, named);
}

}  // namespace

void RotationPriorEstimationOptions::Check() const {
  CheckOptionPositive("PriorEstimation.batch_size", batch_size);
  try {
    PrecisionFromName(precision);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("--PriorEstimation.precision: ") + error.what());
  }
  CheckOptionInRange("PriorEstimation.num_shards", num_shards, 1, kMaxPriorShards);
  CheckOptionInRange("PriorEstimation.shard_index", shard_index, 0, num_shards - 1);
  if (num_shards > 1 && output_path.empty()) {
    throw std::invalid_argument(
        "--PriorEstimation.num_shards > 1 needs --PriorEstimation.output_path: the jobs write shard folders "
        "there, and rotation_prior_importer merges them into the database");
  }
  if (!output_path.empty()) RequireFolderOrAbsent(output_path);
}

RotationPriorEstimationSummary EstimateRotationPriors(const std::string& database_path, const std::string& image_path,
                                                      const std::string& models_path, const std::string& pairs_path,
                                                      const PriorPairSelectionOptions& selection,
                                                      const RotationPriorEstimationOptions& options) {
  torch::set_num_threads(EffectiveNumThreads(options.num_threads));
  RotationPriorEstimationSummary summary;
  // Everything is read and estimated through a read-only connection: a run that fails before its
  // transaction leaves the database's bytes as they were.
  colmap::Database reading = OpenDatabaseForReading(database_path);
  const NamedPairs pairs_of_run = PairsToWrite(PairsToEstimate(database_path, models_path, pairs_path, selection),
                                               reading, options.overwrite, &summary);
  summary.num_pairs_of_run = pairs_of_run.size();
  const ShardRange shard = ShardOfItems(pairs_of_run.size(), options.shard_index, options.num_shards);
  const NamedPairs named_pairs(pairs_of_run.begin() + shard.begin, pairs_of_run.begin() + shard.end);
  const bool write_shard = !options.output_path.empty();
  // A job of a sharded run writes its shard even when it is empty: the importer checks every shard is there.
  if (named_pairs.empty() && !write_shard) return summary;
  std::vector<RotationEstimate> estimates;
  std::vector<std::pair<colmap::image_t, colmap::image_t>> ids;
  if (!named_pairs.empty()) {
    RotationEstimator estimator(ResolveWeightsPath(options.weights), "", PrecisionFromName(options.precision));
    ids = EmbedImagesOfPairs(named_pairs, reading, database_path, image_path,
                             pairs_path.empty() ? database_path : pairs_path, &estimator);
    std::cout << "Embedded " << estimator.num_embeddings_computed() << " images for " << named_pairs.size() << " pairs"
              << std::endl;
    estimates = estimator.EstimatePairs(named_pairs, options.batch_size);
    summary.source = kNetworkPriorSourcePrefix + estimator.weights_id();
  }
  summary.num_priors = estimates.size();
  reading.Close();
  std::vector<colmap::RotationPrior> priors;
  for (const RotationEstimate& estimate : estimates) {
    colmap::RotationPrior prior;
    prior.qvec = ValidPriorQuaternion(estimate.cam2_from_cam1);
    prior.sigma = ValidPriorSigmaRad(DegToRad(estimate.sigma_deg));
    prior.score = estimate.swap_disagreement_deg;
    prior.source = summary.source;
    priors.push_back(prior);
  }
  if (write_shard) {
    summary.shard_folder = WriteShardFolder(pairs_of_run, named_pairs, priors, options);
    return summary;
  }
  colmap::Database database = OpenDatabaseForWriting(database_path);
  colmap::DatabaseTransaction transaction(&database);
  for (size_t k = 0; k < priors.size(); ++k) database.WriteRotationPrior(ids[k].first, ids[k].second, priors[k]);
  return summary;
}

}  // namespace colmapx
