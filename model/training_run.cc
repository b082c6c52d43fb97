#include "model/training_run.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include <torch/torch.h>

#include "common/comma_list.h"
#include "common/file_checks.h"
#include "common/file_digest.h"
#include "common/option_checks.h"
#include "common/threads.h"
#include "model/parameter_transfer.h"
#include "model/rotation_weights.h"

namespace colmapx {
namespace {

std::string ManifestsDigest(const std::string& comma_separated_paths) {
  std::string digest;
  for (const std::string& path : SplitCommas(comma_separated_paths)) {
    digest += (digest.empty() ? "" : ",") + FileDigest(path);
  }
  return digest;
}

// The backbone tensors of either kind of weights that match `backbone` by name and shape, copied into it;
// throws std::invalid_argument when none match.
TransferCount InitializeBackbone(const std::string& weights_path, ResUNetBackbone& backbone) {
  const TransferCount count =
      ReadWeightsSidecar(SidecarPath(weights_path)).is_densecorrvol
          ? CopyMatchingTensors(*LoadDenseCorrVolWeights(weights_path).network->backbone, *backbone)
          : CopyMatchingTensors(*LoadRotationWeights(weights_path).network->backbone, *backbone);
  if (count.copied == 0) throw std::invalid_argument(weights_path + ": no backbone tensor matches this network's");
  return count;
}

Trainee MakeCascadedAttentionTrainee(const TrainingRunOptions& options) {
  RotationNetwork network(RotationNetworkConfig::FromSpec(options.preset));
  nlohmann::json init_sidecar;
  if (!options.init_weights.empty()) {
    LoadedRotationNetwork initial = LoadRotationWeights(options.init_weights, network->config.preset);
    CopyParametersAndBuffers(*initial.network, *network);
    init_sidecar = initial.sidecar.json;
  }
  if (!options.init_backbone_weights.empty()) {
    const TransferCount count = InitializeBackbone(options.init_backbone_weights, network->backbone);
    std::cout << "[rotation_model_trainer] backbone from " << options.init_backbone_weights << ": " << count.copied
              << " tensors copied, " << count.skipped << " left as initialized" << std::endl;
  }
  return {std::make_unique<CascadedAttentionTrainee>(network, options.none_pairs_train_matching,
                                                     options.bin_label_sigma_deg),
          network->config.image_size, init_sidecar};
}

Trainee MakeDenseCorrVolTrainee(const TrainingRunOptions& options) {
  DenseCorrVolNetwork network(DenseCorrVolConfig::FromPreset(options.preset));
  nlohmann::json init_sidecar;
  if (!options.init_weights.empty()) {
    LoadedDenseCorrVol initial = LoadDenseCorrVolWeights(options.init_weights);
    CopyParametersAndBuffers(*initial.network, *network);
    init_sidecar = initial.sidecar.json;
  }
  return {std::make_unique<DenseCorrVolTrainee>(network, options.bin_label_sigma_deg),
          network->config.backbone.image_size, init_sidecar};
}

// What a stage trained on and how, as both the sidecar and its record in "training_stages" keep it.
nlohmann::json StageTrainingOptions(const TrainingRunOptions& options) {
  return {{"overlap_classes", options.overlap_classes},
          {"none_share", options.none_share},
          {"none_pairs_train_matching", options.none_pairs_train_matching},
          {"bin_label_sigma_deg", options.bin_label_sigma_deg}};
}

// The history of the weights: the stages of init_weights, then this one.
nlohmann::json TrainingStages(const nlohmann::json& init_sidecar, const std::string& command_line,
                              const TrainingRunOptions& options) {
  nlohmann::json stages = nlohmann::json::array();
  if (!init_sidecar.is_null()) {
    stages = init_sidecar.value("training_stages", nlohmann::json::array());
    if (stages.empty()) {
      stages.push_back(
          // Copied as they are (provenance): a conversion to int would be undefined for a damaged value.
          {{"command", init_sidecar.value("training_command", nlohmann::json(""))},
           {"steps_used", init_sidecar.value("step", nlohmann::json(0))}});
    }
  }
  nlohmann::json stage = StageTrainingOptions(options);
  stage["command"] = command_line;
  stage["steps_used"] = options.training.steps;
  stages.push_back(stage);
  return stages;
}

// Every file the stage reads: the manifests, the initial weights and their sidecars.
std::vector<std::string> TrainingInputs(const std::string& train_manifest, const TrainingRunOptions& options) {
  std::vector<std::string> inputs;
  for (const std::string& list : {train_manifest, options.val_manifest}) {
    for (const std::string& path : SplitCommas(list)) inputs.push_back(path);
  }
  for (const std::string& weights : {options.init_weights, options.init_backbone_weights}) {
    if (weights.empty()) continue;
    inputs.push_back(weights);
    inputs.push_back(SidecarPath(weights));
  }
  return inputs;
}

}  // namespace

void TrainingRunOptions::Check() const {
  if (architecture != "cascaded_attention" && architecture != "densecorrvol") {
    throw std::invalid_argument("--architecture must be cascaded_attention or densecorrvol, not '" + architecture +
                                "'");
  }
  if (architecture == "densecorrvol" && !init_backbone_weights.empty()) {
    throw std::invalid_argument("--init_backbone_weights is for cascaded_attention");
  }
  if (architecture == "densecorrvol" && !none_pairs_train_matching) {
    throw std::invalid_argument("--none_pairs_train_matching 0 is for cascaded_attention");
  }
  if (architecture == "densecorrvol") {
    DenseCorrVolConfig::FromPreset(preset).Check();
  } else {
    RotationNetworkConfig::FromSpec(preset).Check();
  }
  CheckOptionNonNegative("max_val_pairs", max_val_pairs);
  KeepOverlapClasses({}, overlap_classes);  // throws for an unknown class name
  if (none_share != -1.0) CheckOptionInRange("none_share", none_share, 0.0, 1.0);
  CheckOptionInRange("bin_label_sigma_deg", bin_label_sigma_deg, 0.0, 90.0);
  if (bin_label_sigma_deg > 0 && architecture == "cascaded_attention" &&
      !RotationNetworkConfig::FromSpec(preset).UsesYawPitchBins()) {
    throw std::invalid_argument("--bin_label_sigma_deg is for the yaw_pitch_bins head and densecorrvol");
  }
  training.Check();
}

std::vector<PairRecord> ReadPairManifests(const std::string& comma_separated_paths) {
  std::vector<PairRecord> pairs;
  for (const std::string& path : SplitCommas(comma_separated_paths)) {
    const std::vector<PairRecord> more = ReadPairManifest(path);
    pairs.insert(pairs.end(), more.begin(), more.end());
  }
  return pairs;
}

std::vector<PairRecord> KeepOverlapClasses(std::vector<PairRecord> pairs, const std::string& comma_separated_names) {
  if (comma_separated_names.empty() || comma_separated_names == "all") return pairs;
  std::vector<OverlapClass> keep;
  for (const std::string& name : SplitCommas(comma_separated_names)) keep.push_back(OverlapClassFromName(name));
  pairs.erase(
      std::remove_if(pairs.begin(), pairs.end(),
                     [&](const PairRecord& p) { return std::find(keep.begin(), keep.end(), p.overlap) == keep.end(); }),
      pairs.end());
  return pairs;
}

std::vector<PairRecord> LimitNoneShare(std::vector<PairRecord> pairs, double share, uint64_t seed) {
  if (share < 0) return pairs;
  std::vector<size_t> none;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (pairs[i].overlap == OverlapClass::kNone) none.push_back(i);
  }
  const double others = static_cast<double>(pairs.size() - none.size());
  // The most None pairs n with n / (n + others) <= share.
  const size_t keep =
      share >= 1 ? none.size() : std::min(none.size(), static_cast<size_t>(std::floor(share * others / (1 - share))));
  std::shuffle(none.begin(), none.end(), std::mt19937_64(seed));
  std::vector<bool> dropped(pairs.size(), false);
  for (size_t k = keep; k < none.size(); ++k) dropped[none[k]] = true;
  std::vector<PairRecord> kept;
  kept.reserve(pairs.size() - (none.size() - keep));
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!dropped[i]) kept.push_back(std::move(pairs[i]));
  }
  return kept;
}

Trainee MakeTrainee(const TrainingRunOptions& options) {
  options.Check();
  return options.architecture == "densecorrvol" ? MakeDenseCorrVolTrainee(options)
                                                : MakeCascadedAttentionTrainee(options);
}

TrainingResult RunTrainingStage(const std::string& train_manifest, const std::string& output_path,
                                const std::string& command_line, const TrainingRunOptions& options) {
  const std::vector<std::string> inputs = TrainingInputs(train_manifest, options);
  RequireOutputApartFromInputs(output_path, inputs);
  RequireOutputApartFromInputs(SidecarPath(output_path), inputs);
  torch::set_num_threads(EffectiveNumThreads(options.num_threads));
  torch::manual_seed(options.seed);
  TrainingOptions training = options.training;
  training.seed = static_cast<uint64_t>(options.seed);
  training.checkpoint_dir = options.checkpoint_path.empty() ? output_path + ".checkpoints" : options.checkpoint_path;
  training.log = [](const std::string& line) { std::cout << "[rotation_model_trainer] " << line << std::endl; };
  training.sidecar = StageTrainingOptions(options);
  training.sidecar["training_command"] = command_line;
  training.sidecar["train_manifest_digest"] = ManifestsDigest(train_manifest);
  Trainee trainee = MakeTrainee(options);
  training.sidecar["training_stages"] = TrainingStages(trainee.init_sidecar, command_line, options);
  const int size = trainee.image_size;
  const PairDataset train = PairDataset::FromPairs(
      LimitNoneShare(KeepOverlapClasses(ReadPairManifests(train_manifest), options.overlap_classes), options.none_share,
                     static_cast<uint64_t>(options.seed)),
      size);
  const PairDataset val =
      options.val_manifest.empty()
          ? PairDataset()
          : PairDataset::FromPairs(ReadPairManifests(options.val_manifest), size).Subset(options.max_val_pairs);
  training.log(options.architecture + " preset " + options.preset + ", " + std::to_string(train.size()) +
               " training pairs, " + std::to_string(val.size()) + " validation pairs, " +
               std::to_string(training.steps) + " steps of " + std::to_string(training.batch_size));
  const TrainingResult result = TrainNetwork(*trainee.network, train, val, training);
  nlohmann::json sidecar = training.sidecar;
  sidecar["step"] = result.steps_done;
  sidecar["final_train_loss"] = result.last_train_loss;
  trainee.network->Save(output_path, sidecar);
  training.log("weights: " + output_path + " (+ .json)");
  return result;
}

}  // namespace colmapx
