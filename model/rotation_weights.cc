#include "model/rotation_weights.h"

#include "common/atomic_file.h"
#include "model/network_input.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace colmapx {
namespace {

nlohmann::json InputNormalization(int image_size) {
  return {{"color", "RGB"},
          {"range", "[0, 1]"},
          {"mean", {0.485, 0.456, 0.406}},
          {"std", {0.229, 0.224, 0.225}},
          {"fov_deg", kNetworkFovDeg},
          {"size", image_size}};
}

template <typename Holder>
void SaveModuleWithSidecar(Holder& network, const std::string& weights_path, const nlohmann::json& sidecar) {
  WriteThroughTemporary(weights_path, [&](const std::string& temporary) {
    try {
      torch::save(network, temporary);
    } catch (const c10::Error& error) {
      throw std::runtime_error(weights_path + ": cannot write the weights: " + error.what_without_backtrace());
    }
  });
  WriteRotationSidecar(weights_path, sidecar);
}

// The checked sidecar of `weights_path`, of the DenseCorrVol format or not as `densecorrvol` says.
WeightsSidecar ReadSidecarOf(const std::string& weights_path, bool densecorrvol) {
  if (!std::filesystem::is_regular_file(weights_path))
    throw std::runtime_error(weights_path + ": no such weights file");
  WeightsSidecar sidecar = ReadWeightsSidecar(SidecarPath(weights_path));
  if (sidecar.is_densecorrvol != densecorrvol) {
    throw std::runtime_error(SidecarPath(weights_path) + ": not a colmap-extended " +
                             (densecorrvol ? "DenseCorrVol" : "rotation network") + " sidecar");
  }
  return sidecar;
}

template <typename Holder>
void LoadModuleOrThrow(Holder& network, const std::string& weights_path, const std::string& preset) {
  try {
    torch::load(network, weights_path);
  } catch (const c10::Error& error) {
    throw std::runtime_error(
        weights_path + ": cannot load into a '" + preset +
        "' network (truncated file, or weights of another configuration): " + error.what_without_backtrace());
  }
  network->eval();
}

}  // namespace

void SaveRotationWeights(RotationNetwork& network, const std::string& weights_path, nlohmann::json sidecar) {
  sidecar["format"] = kRotationNetworkSidecarFormat;
  sidecar["preset"] = network->config.preset;
  sidecar["config"] = network->config.ToJson();
  sidecar["input"] = InputNormalization(network->config.image_size);
  SaveModuleWithSidecar(network, weights_path, sidecar);
}

LoadedRotationNetwork LoadRotationWeights(const std::string& weights_path, const std::string& expected_preset) {
  const WeightsSidecar sidecar = ReadSidecarOf(weights_path, /*densecorrvol=*/false);
  const std::string& preset = sidecar.network_config.preset;
  if (!expected_preset.empty() && preset != expected_preset) {
    throw std::runtime_error(weights_path + ": weights of preset '" + preset + "', expected '" + expected_preset + "'");
  }
  LoadedRotationNetwork loaded{RotationNetwork(sidecar.network_config), sidecar};
  LoadModuleOrThrow(loaded.network, weights_path, preset);
  return loaded;
}

void SaveDenseCorrVolWeights(DenseCorrVolNetwork& network, const std::string& weights_path, nlohmann::json sidecar) {
  sidecar["format"] = kDenseCorrVolSidecarFormat;
  sidecar["preset"] = network->config.preset;
  sidecar["config"] = network->config.ToJson();
  sidecar["input"] = InputNormalization(network->config.backbone.image_size);
  SaveModuleWithSidecar(network, weights_path, sidecar);
}

LoadedDenseCorrVol LoadDenseCorrVolWeights(const std::string& weights_path) {
  const WeightsSidecar sidecar = ReadSidecarOf(weights_path, /*densecorrvol=*/true);
  LoadedDenseCorrVol loaded{DenseCorrVolNetwork(sidecar.densecorrvol_config), sidecar};
  LoadModuleOrThrow(loaded.network, weights_path, sidecar.densecorrvol_config.preset);
  return loaded;
}

}  // namespace colmapx
