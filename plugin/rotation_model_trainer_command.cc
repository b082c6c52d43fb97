// rotation_model_trainer: trains the rotation network (--architecture cascaded_attention, the default) or the
// DenseCorrVol baseline (--architecture densecorrvol) on pair manifests (panorama_pair_generator; several
// comma-separated manifests are concatenated), with checkpoints every N steps; re-running the same command
// resumes from the last checkpoint.
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "model/pair_manifest.h"
#include "model/parameter_transfer.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "plugin/commands.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

std::vector<PairRecord> KeepClasses(std::vector<PairRecord> pairs, const std::string& classes) {
  if (classes.empty() || classes == "all") return pairs;
  std::vector<OverlapClass> keep;
  std::stringstream stream(classes);
  for (std::string name; std::getline(stream, name, ',');) keep.push_back(OverlapClassFromName(name));
  pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                             [&](const PairRecord& p) {
                               return std::find(keep.begin(), keep.end(), p.overlap) == keep.end();
                             }),
              pairs.end());
  return pairs;
}

std::vector<PairRecord> ReadPairManifests(const std::string& paths) {
  std::vector<PairRecord> pairs;
  std::stringstream stream(paths);
  for (std::string path; std::getline(stream, path, ',');) {
    const std::vector<PairRecord> more = ReadPairManifest(path);
    pairs.insert(pairs.end(), more.begin(), more.end());
  }
  return pairs;
}

std::string ManifestsDigest(const std::string& paths) {
  std::string digest;
  std::stringstream stream(paths);
  for (std::string path; std::getline(stream, path, ',');) digest += (digest.empty() ? "" : ",") + FileDigest(path);
  return digest;
}

struct Trainee {
  std::unique_ptr<TrainablePairModel> model;
  int image_size = 0;
  nlohmann::json init_sidecar;  // of --init_weights, null without
};

// The backbone tensors of either kind of weights that match `backbone` by name and shape, copied into it;
// throws std::invalid_argument when none match.
TransferCount InitializeBackbone(const std::string& weights_path, ResUNetBackbone& backbone) {
  const TransferCount count =
      IsDenseCorrVolWeights(weights_path)
          ? CopyMatchingTensors(*LoadDenseCorrVolWeights(weights_path).network->backbone, *backbone)
          : CopyMatchingTensors(*LoadRotationWeights(weights_path).network->backbone, *backbone);
  if (count.copied == 0) throw std::invalid_argument(weights_path + ": no backbone tensor matches this network's");
  return count;
}

Trainee MakeTrainee(const std::string& architecture, const std::string& preset, const std::string& init_weights,
                    const std::string& init_backbone_weights) {
  if (architecture == "cascaded_attention") {
    RotationNetwork network(RotationNetworkConfig::FromSpec(preset));
    nlohmann::json init_sidecar;
    if (!init_weights.empty()) {
      LoadedRotationNetwork initial = LoadRotationWeights(init_weights, network->config.preset);
      CopyParametersAndBuffers(*initial.network, *network);
      init_sidecar = initial.sidecar;
    }
    if (!init_backbone_weights.empty()) {
      const TransferCount count = InitializeBackbone(init_backbone_weights, network->backbone);
      std::cout << "[rotation_model_trainer] backbone from " << init_backbone_weights << ": " << count.copied
                << " tensors copied, " << count.skipped << " left as initialized" << std::endl;
    }
    return {std::make_unique<CascadedAttentionTrainee>(network), network->config.image_size, init_sidecar};
  }
  if (architecture == "densecorrvol") {
    if (!init_backbone_weights.empty()) throw std::invalid_argument("--init_backbone_weights is for cascaded_attention");
    DenseCorrVolNetwork network(DenseCorrVolConfig::FromPreset(preset));
    nlohmann::json init_sidecar;
    if (!init_weights.empty()) {
      LoadedDenseCorrVol initial = LoadDenseCorrVolWeights(init_weights);
      CopyParametersAndBuffers(*initial.network, *network);
      init_sidecar = initial.sidecar;
    }
    return {std::make_unique<DenseCorrVolTrainee>(network), network->config.backbone.image_size, init_sidecar};
  }
  throw std::invalid_argument("--architecture must be cascaded_attention or densecorrvol, not '" + architecture + "'");
}

}  // namespace

int RunRotationModelTrainer(int argc, char** argv) {
  std::string architecture = "cascaded_attention", preset = "compact", train_manifest, val_manifest, output_path, checkpoint_path, overlap_classes = "all",
              init_weights, init_backbone_weights;
  TrainingOptions training;
  int num_threads = 2, max_val_pairs = 300, seed = 1, steps = 1000;
  colmap::OptionManager options;
  options.AddDefaultOption("architecture", &architecture, "cascaded_attention or densecorrvol (baseline)");
  options.AddDefaultOption("preset", &preset, "paper or compact (cascaded_attention: with overrides, compact:model_dim=64)");
  options.AddRequiredOption("train_manifest", &train_manifest, "pairs.csv, or several separated by commas");
  options.AddDefaultOption("val_manifest", &val_manifest, "pairs.csv, or several separated by commas");
  options.AddRequiredOption("output_path", &output_path, "weights file (a .json sidecar is written beside it)");
  options.AddDefaultOption("checkpoint_path", &checkpoint_path, "default: OUTPUT_PATH.checkpoints");
  options.AddDefaultOption("init_weights", &init_weights, "start from these weights (e.g. a Large/Small stage)");
  options.AddDefaultOption("init_backbone_weights", &init_backbone_weights,
                           "start the backbone from these weights' (e.g. DenseCorrVol's) where names and "
                           "shapes match");
  options.AddDefaultOption("overlap_classes", &overlap_classes, "all, or e.g. Large,Small");
  options.AddDefaultOption("steps", &steps);
  options.AddDefaultOption("batch_size", &training.batch_size);
  options.AddDefaultOption("learning_rate", &training.learning_rate);
  options.AddDefaultOption("final_lr_fraction", &training.final_lr_fraction, "linear decay to lr * this; 1: constant");
  options.AddDefaultOption("checkpoint_every", &training.checkpoint_every);
  options.AddDefaultOption("validate_every", &training.validate_every);
  options.AddDefaultOption("log_every", &training.log_every);
  options.AddDefaultOption("max_val_pairs", &max_val_pairs);
  options.AddDefaultOption("swap_augmentation", &training.swap_augmentation);
  options.AddDefaultOption("seed", &seed);
  options.AddDefaultOption("num_threads", &num_threads);
  options.Parse(argc, argv);

  try {
    torch::set_num_threads(num_threads);
    torch::manual_seed(seed);
    training.steps = steps;
    training.seed = static_cast<uint64_t>(seed);
    training.checkpoint_dir = checkpoint_path.empty() ? output_path + ".checkpoints" : checkpoint_path;
    training.log = [](const std::string& line) { std::cout << "[rotation_model_trainer] " << line << std::endl; };
    std::ostringstream command;
    for (int k = 0; k < argc; ++k) command << (k ? " " : "") << argv[k];
    training.sidecar = {{"training_command", command.str()},
                        {"train_manifest_digest", ManifestsDigest(train_manifest)},
                        {"overlap_classes", overlap_classes}};
    Trainee trainee = MakeTrainee(architecture, preset, init_weights, init_backbone_weights);
    // The history of the weights: the stages of --init_weights, then this one.
    nlohmann::json stages = nlohmann::json::array();
    if (!trainee.init_sidecar.is_null()) {
      stages = trainee.init_sidecar.value("training_stages", nlohmann::json::array());
      if (stages.empty()) {
        stages.push_back({{"command", trainee.init_sidecar.value("training_command", "")},
                          {"steps_used", trainee.init_sidecar.value("step", 0)}});
      }
    }
    stages.push_back({{"command", command.str()}, {"steps_used", steps}, {"overlap_classes", overlap_classes}});
    training.sidecar["training_stages"] = stages;
    const int size = trainee.image_size;
    const PairDataset train =
        PairDataset::FromPairs(KeepClasses(ReadPairManifests(train_manifest), overlap_classes), size);
    const PairDataset val = val_manifest.empty()
                                ? PairDataset()
                                : PairDataset::FromPairs(ReadPairManifests(val_manifest), size).Subset(max_val_pairs);
    training.log(architecture + " preset " + preset + ", " + std::to_string(train.size()) + " training pairs, " +
                 std::to_string(val.size()) + " validation pairs, " + std::to_string(steps) + " steps of " +
                 std::to_string(training.batch_size));
    const TrainingResult result = TrainPairModel(*trainee.model, train, val, training);
    nlohmann::json sidecar = training.sidecar;
    sidecar["step"] = result.steps_done;
    sidecar["final_train_loss"] = result.last_train_loss;
    trainee.model->Save(output_path, sidecar);
    training.log("weights: " + output_path + " (+ .json)");
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_model_trainer: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
