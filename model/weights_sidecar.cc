#include "model/weights_sidecar.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"

namespace colmapx {

std::string SidecarPath(const std::string& weights_path) { return weights_path + ".json"; }

double NetworkFovDeg(const nlohmann::json& sidecar) {
  const nlohmann::json& input = sidecar.contains("input") ? sidecar.at("input") : nlohmann::json::object();
  if (!input.is_object()) throw std::runtime_error("weights sidecar: input is not a JSON object");
  const nlohmann::json& fov = input.contains("fov_deg") ? input.at("fov_deg") : nlohmann::json(kNetworkFovDeg);
  if (!fov.is_number()) throw std::runtime_error("weights sidecar: input.fov_deg is not a number: " + fov.dump());
  const double fov_deg = fov.get<double>();
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) {
    throw std::runtime_error("weights sidecar: input.fov_deg " + fov.dump() + " is not in (0, 180)");
  }
  return fov_deg;
}

namespace {

OverlapSpecialist OverlapSpecialistFromJson(const nlohmann::json& json) {
  if (!json.is_object()) throw std::invalid_argument("overlap_specialist is not a JSON object");
  const nlohmann::json weights = json.value("weights", nlohmann::json());
  const nlohmann::json angle = json.value("max_predicted_angle_deg", nlohmann::json());
  if (!weights.is_string() || weights.get<std::string>().empty()) {
    throw std::invalid_argument("overlap_specialist.weights must name a weights file, not " + weights.dump());
  }
  if (!angle.is_number() || !(angle.get<double>() > 0.0 && angle.get<double>() <= 180.0)) {
    throw std::invalid_argument("overlap_specialist.max_predicted_angle_deg must be in (0, 180], not " + angle.dump());
  }
  return {weights.get<std::string>(), angle.get<double>()};
}

}  // namespace

std::string OverlapSpecialistPath(const std::string& weights_path, const OverlapSpecialist& specialist) {
  return (std::filesystem::path(weights_path).parent_path() / specialist.weights).string();
}

WeightsSidecar ParseWeightsSidecar(const std::string& text, const std::string& source) {
  WeightsSidecar sidecar;
  sidecar.json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (sidecar.json.is_discarded()) throw std::runtime_error(source + ": not valid JSON");
  if (!sidecar.json.is_object()) throw std::runtime_error(source + ": not a JSON object");
  const nlohmann::json& format = sidecar.json.contains("format") ? sidecar.json.at("format") : nlohmann::json();
  sidecar.is_densecorrvol = format == kDenseCorrVolSidecarFormat;
  if (!sidecar.is_densecorrvol && format != kRotationNetworkSidecarFormat) {
    throw std::runtime_error(source + ": not a colmap-extended weights sidecar (format " + format.dump() + ")");
  }
  try {
    if (!sidecar.json.contains("config")) throw std::invalid_argument("no config");
    const nlohmann::json& config = sidecar.json.at("config");
    if (sidecar.is_densecorrvol) {
      sidecar.densecorrvol_config = DenseCorrVolConfig::FromJson(config);
      sidecar.densecorrvol_config.Check();
    } else {
      sidecar.network_config = RotationNetworkConfig::FromJson(config);
      sidecar.network_config.Check();
    }
    sidecar.calibration = SigmaCalibration::FromJson(
        sidecar.json.contains("sigma_calibration") ? sidecar.json.at("sigma_calibration") : nlohmann::json());
    sidecar.fov_deg = NetworkFovDeg(sidecar.json);
    if (sidecar.json.contains("mirror_ensemble")) {
      const nlohmann::json& mirror = sidecar.json.at("mirror_ensemble");
      if (!mirror.is_boolean()) throw std::invalid_argument("mirror_ensemble must be true or false, not " + mirror.dump());
      sidecar.mirror_ensemble = mirror.get<bool>();
    }
    if (sidecar.calibration.mirror_ensemble != sidecar.mirror_ensemble) sidecar.calibration = SigmaCalibration();
    if (sidecar.json.contains("overlap_specialist")) {
      sidecar.overlap_specialist = OverlapSpecialistFromJson(sidecar.json.at("overlap_specialist"));
    }
  } catch (const std::exception& error) {
    throw std::runtime_error(source + ": " + error.what());
  }
  return sidecar;
}

WeightsSidecar ReadWeightsSidecar(const std::string& sidecar_path) {
  std::ifstream stream(sidecar_path, std::ios::binary);
  if (!stream) throw std::runtime_error(sidecar_path + ": missing sidecar of the weights (preset and sizes)");
  std::ostringstream text;
  text << stream.rdbuf();
  if (stream.bad()) throw std::runtime_error(sidecar_path + ": cannot read the sidecar");
  return ParseWeightsSidecar(text.str(), sidecar_path);
}

void WriteRotationSidecar(const std::string& weights_path, const nlohmann::json& sidecar) {
  WriteFileAtomically(SidecarPath(weights_path), sidecar.dump(2) + "\n");
}

}  // namespace colmapx
