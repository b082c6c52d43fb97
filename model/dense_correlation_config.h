// The sizes of the DenseCorrVol baseline (model/dense_correlation_network.h), apart from LibTorch so that a
// weights sidecar can be checked without building a network.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

#include "model/rotation_network_config.h"

namespace colmapx {

struct DenseCorrVolConfig {
  std::string preset = "paper";
  RotationNetworkConfig backbone;              // only the ResUNet fields and image_size are used
  std::array<int, 2> head_planes = {128, 64};  // the two bottlenecks of each head (outputs 4x)
  int head_hidden_dim = 512;
  int angle_bins = 360;

  // Cai et al.: the paper backbone with C = 32 (32 x 32 features, 1024 x 32 x 32 volume).
  static DenseCorrVolConfig Paper();
  // The compact preset's backbone (8 x 8 features) with C = 32, heads scaled to the 64-channel volume: the
  // same data and budget as the compact cascaded-attention network on 2 CPU cores.
  static DenseCorrVolConfig Compact();
  // "paper" or "compact"; throws std::invalid_argument naming another name.
  static DenseCorrVolConfig FromPreset(const std::string& name);

  nlohmann::json ToJson() const;
  // Throws std::invalid_argument naming an unknown or mistyped field.
  static DenseCorrVolConfig FromJson(const nlohmann::json& json);

  // Throws std::invalid_argument naming the first bad value (the backbone's with it).
  void Check() const;
};

}  // namespace colmapx
