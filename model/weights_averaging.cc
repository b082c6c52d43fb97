#include "model/weights_averaging.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/file_digest.h"
#include "model/parameter_transfer.h"
#include "model/rotation_weights.h"

namespace colmapx {
namespace {

void CheckShares(const std::vector<WeightsFileShare>& inputs, const std::string& output_path) {
  if (inputs.size() < 2) throw std::invalid_argument("averaging needs at least two weights files");
  double sum = 0;
  for (const WeightsFileShare& input : inputs) {
    if (!(input.fraction >= 0 && input.fraction <= 1)) {
      std::ostringstream message;
      message << input.path << ": fraction " << input.fraction << " is outside [0, 1]";
      throw std::invalid_argument(message.str());
    }
    sum += input.fraction;
    std::error_code error;
    if (std::filesystem::equivalent(input.path, output_path, error)) {
      throw std::invalid_argument(output_path + ": the output is one of the inputs");
    }
  }
  if (std::abs(sum - 1) > 1e-6) {
    std::ostringstream message;
    message << "the fractions sum to " << sum << ", not 1";
    throw std::invalid_argument(message.str());
  }
}

// Loads every input as the network `Loaded` holds, refusing one whose config differs from the first's. The
// configs compare as loaded, defaults filled in: a sidecar written before a field existed omits it.
template <typename Loaded, typename Load>
std::vector<Loaded> LoadAll(const std::vector<WeightsFileShare>& inputs, Load load) {
  std::vector<Loaded> loaded;
  for (const WeightsFileShare& input : inputs) {
    loaded.push_back(load(input.path));
    if (loaded.back().network->config.ToJson() != loaded.front().network->config.ToJson()) {
      throw std::runtime_error(SidecarPath(input.path) + ": another network configuration than " +
                               SidecarPath(inputs.front().path) + "'s; only weights of one configuration average");
    }
  }
  return loaded;
}

nlohmann::json AveragedSidecar(const std::vector<WeightsFileShare>& inputs, const nlohmann::json& last_sidecar) {
  nlohmann::json sidecar = last_sidecar;
  sidecar.erase("sigma_calibration");
  sidecar.erase("overlap_specialist");  // an average is one network; routing is the shipper's choice
  nlohmann::json sources = nlohmann::json::array();
  for (const WeightsFileShare& input : inputs) {
    sources.push_back({{"path", input.path}, {"fraction", input.fraction}, {"weights_digest", FileDigest(input.path)}});
  }
  sidecar["averaged_from"] = sources;
  return sidecar;
}

template <typename Loaded, typename Load, typename Save>
void AverageLoaded(const std::vector<WeightsFileShare>& inputs, const std::string& output_path, Load load, Save save) {
  std::vector<Loaded> loaded = LoadAll<Loaded>(inputs, load);
  std::vector<const torch::nn::Module*> modules;
  std::vector<double> fractions;
  for (size_t i = 0; i < inputs.size(); ++i) {
    modules.push_back(loaded[i].network.get());
    fractions.push_back(inputs[i].fraction);
  }
  // The first input's network becomes the average: each tensor's sum is complete before it is written.
  auto& average = loaded.front().network;
  AverageParametersAndBuffers(modules, fractions, *average);
  save(average, output_path, AveragedSidecar(inputs, loaded.back().sidecar.json));
}

}  // namespace

void AverageWeightsFiles(const std::vector<WeightsFileShare>& inputs, const std::string& output_path) {
  CheckShares(inputs, output_path);
  if (ReadWeightsSidecar(SidecarPath(inputs.front().path)).is_densecorrvol) {
    AverageLoaded<LoadedDenseCorrVol>(
        inputs, output_path, [](const std::string& path) { return LoadDenseCorrVolWeights(path); },
        [](DenseCorrVolNetwork& network, const std::string& path, const nlohmann::json& sidecar) {
          SaveDenseCorrVolWeights(network, path, sidecar);
        });
  } else {
    AverageLoaded<LoadedRotationNetwork>(
        inputs, output_path, [](const std::string& path) { return LoadRotationWeights(path); },
        [](RotationNetwork& network, const std::string& path, const nlohmann::json& sidecar) {
          SaveRotationWeights(network, path, sidecar);
        });
  }
}

}  // namespace colmapx
