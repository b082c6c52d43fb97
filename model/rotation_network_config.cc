#include "model/rotation_network_config.h"

#include <stdexcept>

namespace colmapx {

RotationNetworkConfig RotationNetworkConfig::Paper() { return RotationNetworkConfig(); }

RotationNetworkConfig RotationNetworkConfig::Compact() {
  RotationNetworkConfig config;
  config.preset = "compact";
  config.stem_channels = 32;
  config.stage_planes = {16, 32, 64};
  config.stage_blocks = {1, 1, 1};
  config.feature_channels = 64;
  config.upsampling_stages = 1;  // 16 x 16 tokens per image
  config.model_dim = 64;
  config.decoder0_layers = 1;
  config.decoder_ffn_dim = 128;
  config.encoder_layers = 2;
  config.encoder_ffn_dim = 192;
  config.cascade_layers = 1;
  config.head_hidden_dim = 64;
  return config;
}

RotationNetworkConfig RotationNetworkConfig::FromPreset(const std::string& name) {
  if (name == "paper") return Paper();
  if (name == "compact") return Compact();
  throw std::invalid_argument("unknown rotation network preset '" + name + "' (paper or compact)");
}

void RotationNetworkConfig::Check() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("rotation network config: " + what);
  };
  require(image_size > 0 && image_size % 16 == 0, "image_size must be a positive multiple of 16");
  require(model_dim % 2 == 0, "model_dim must be even (two positional tables of model_dim / 2)");
  require(num_heads > 0 && model_dim % num_heads == 0, "model_dim must be divisible by num_heads");
  require(dropout >= 0.0 && dropout < 1.0, "dropout must be in [0, 1)");
  require(decoder0_layers > 0 && encoder_layers > 0 && cascade_layers > 0, "layer counts must be positive");
  for (int k = 0; k < 3; ++k) require(stage_planes[k] > 0 && stage_blocks[k] > 0, "stage sizes must be positive");
  require(upsampling_stages >= 0 && upsampling_stages <= 2, "upsampling_stages must be 0, 1 or 2");
}

}  // namespace colmapx
