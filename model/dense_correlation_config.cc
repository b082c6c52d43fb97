#include "model/dense_correlation_config.h"

#include "model/json_fields.h"

#include <stdexcept>

namespace colmapx {

DenseCorrVolConfig DenseCorrVolConfig::Paper() {
  DenseCorrVolConfig config;
  config.preset = "paper";
  config.backbone = RotationNetworkConfig::Paper();
  config.backbone.feature_channels = 32;
  return config;
}

DenseCorrVolConfig DenseCorrVolConfig::Compact() {
  DenseCorrVolConfig config;
  config.preset = "compact";
  config.backbone = RotationNetworkConfig::Compact();
  config.backbone.feature_channels = 32;
  config.head_planes = {32, 16};
  return config;
}

DenseCorrVolConfig DenseCorrVolConfig::FromPreset(const std::string& name) {
  if (name == "paper") return Paper();
  if (name == "compact") return Compact();
  throw std::invalid_argument("unknown DenseCorrVol preset '" + name + "' (paper or compact)");
}

nlohmann::json DenseCorrVolConfig::ToJson() const {
  return {{"preset", preset},
          {"backbone", backbone.ToJson()},
          {"head_planes", head_planes},
          {"head_hidden_dim", head_hidden_dim},
          {"angle_bins", angle_bins}};
}

DenseCorrVolConfig DenseCorrVolConfig::FromJson(const nlohmann::json& json) {
  if (!json.is_object()) throw std::invalid_argument("DenseCorrVol config: expected a JSON object");
  DenseCorrVolConfig config;
  try {
    for (const auto& item : json.items()) {
      if (item.key() == "preset") {
        ReadJsonField(item.value(), &config.preset);
      } else if (item.key() == "backbone") {
        config.backbone = RotationNetworkConfig::FromJson(item.value());
      } else if (item.key() == "head_planes") {
        ReadJsonField(item.value(), &config.head_planes);
      } else if (item.key() == "head_hidden_dim") {
        ReadJsonField(item.value(), &config.head_hidden_dim);
      } else if (item.key() == "angle_bins") {
        ReadJsonField(item.value(), &config.angle_bins);
      } else {
        throw std::invalid_argument("unknown field '" + item.key() + "'");
      }
    }
  } catch (const nlohmann::json::exception& error) {
    throw std::invalid_argument(std::string("DenseCorrVol config: wrong type: ") + error.what());
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("DenseCorrVol config: ") + error.what());
  }
  return config;
}

void DenseCorrVolConfig::Check() const {
  backbone.Check();
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("DenseCorrVol config: " + what);
  };
  const int most = RotationNetworkConfig::kMaxWidth;
  const std::string range = " must be in [1, " + std::to_string(most) + "]";
  for (int k = 0; k < 2; ++k) require(head_planes[k] > 0 && head_planes[k] <= most, "head_planes" + range);
  require(head_hidden_dim > 0 && head_hidden_dim <= most, "head_hidden_dim" + range);
  require(angle_bins >= 2 * kYawPitchRefinementHalfWindow + 1 && angle_bins <= 3600,
          "angle_bins must be in [" + std::to_string(2 * kYawPitchRefinementHalfWindow + 1) + ", 3600]");
}

}  // namespace colmapx
