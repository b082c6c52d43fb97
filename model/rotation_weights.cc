#include "model/rotation_weights.h"

#include "common/atomic_file.h"
#include "model/network_input.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace colmapx {
namespace {

constexpr const char* kFormat = "colmap-extended rotation network v1";
constexpr const char* kDenseCorrVolFormat = "colmap-extended densecorrvol v1";

}  // namespace

std::string SidecarPath(const std::string& weights_path) { return weights_path + ".json"; }

void WriteRotationSidecar(const std::string& weights_path, const nlohmann::json& sidecar) {
  WriteFileAtomically(SidecarPath(weights_path), sidecar.dump(2) + "\n");
}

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

// The sidecar of `weights_path`, checked to be of `format` (described as `what` in errors).
nlohmann::json ReadSidecar(const std::string& weights_path, const std::string& format, const std::string& what) {
  const std::string sidecar_path = SidecarPath(weights_path);
  if (!std::filesystem::is_regular_file(weights_path))
    throw std::runtime_error(weights_path + ": no such weights file");
  std::ifstream stream(sidecar_path);
  if (!stream) throw std::runtime_error(sidecar_path + ": missing sidecar of the weights (preset and sizes)");
  nlohmann::json sidecar;
  try {
    sidecar = nlohmann::json::parse(stream);
  } catch (const nlohmann::json::exception& error) {
    throw std::runtime_error(sidecar_path + ": not valid JSON: " + error.what());
  }
  if (sidecar.value("format", "") != format) throw std::runtime_error(sidecar_path + ": not a " + what + " sidecar");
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
  sidecar["format"] = kFormat;
  sidecar["preset"] = network->config.preset;
  sidecar["config"] = network->config.ToJson();
  sidecar["input"] = InputNormalization(network->config.image_size);
  SaveModuleWithSidecar(network, weights_path, sidecar);
}

LoadedRotationNetwork LoadRotationWeights(const std::string& weights_path, const std::string& expected_preset) {
  LoadedRotationNetwork loaded;
  loaded.sidecar = ReadSidecar(weights_path, kFormat, "colmap-extended rotation network");
  const std::string preset = loaded.sidecar.value("preset", "");
  if (!expected_preset.empty() && preset != expected_preset) {
    throw std::runtime_error(weights_path + ": weights of preset '" + preset + "', expected '" + expected_preset + "'");
  }
  try {
    loaded.network = RotationNetwork(RotationNetworkConfig::FromJson(loaded.sidecar.at("config")));
  } catch (const std::exception& error) {
    throw std::runtime_error(SidecarPath(weights_path) + ": " + error.what());
  }
  LoadModuleOrThrow(loaded.network, weights_path, preset);
  return loaded;
}

void SaveDenseCorrVolWeights(DenseCorrVolNetwork& network, const std::string& weights_path, nlohmann::json sidecar) {
  sidecar["format"] = kDenseCorrVolFormat;
  sidecar["preset"] = network->config.preset;
  sidecar["config"] = network->config.ToJson();
  sidecar["input"] = InputNormalization(network->config.backbone.image_size);
  SaveModuleWithSidecar(network, weights_path, sidecar);
}

LoadedDenseCorrVol LoadDenseCorrVolWeights(const std::string& weights_path) {
  LoadedDenseCorrVol loaded;
  loaded.sidecar = ReadSidecar(weights_path, kDenseCorrVolFormat, "colmap-extended DenseCorrVol");
  try {
    loaded.network = DenseCorrVolNetwork(DenseCorrVolConfig::FromJson(loaded.sidecar.at("config")));
  } catch (const std::exception& error) {
    throw std::runtime_error(SidecarPath(weights_path) + ": " + error.what());
  }
  LoadModuleOrThrow(loaded.network, weights_path, loaded.sidecar.value("preset", ""));
  return loaded;
}

bool IsDenseCorrVolWeights(const std::string& weights_path) {
  std::ifstream stream(SidecarPath(weights_path));
  if (!stream) return false;
  const nlohmann::json sidecar = nlohmann::json::parse(stream, nullptr, /*allow_exceptions=*/false);
  return sidecar.is_object() && sidecar.value("format", "") == kDenseCorrVolFormat;
}

double NetworkFovDeg(const nlohmann::json& sidecar) {
  const nlohmann::json input = sidecar.value("input", nlohmann::json::object());
  const double fov_deg = input.value("fov_deg", kNetworkFovDeg);
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) {
    throw std::runtime_error("weights sidecar: input.fov_deg " + std::to_string(fov_deg) + " is not in (0, 180)");
  }
  return fov_deg;
}

}  // namespace colmapx
