#include "model/rotation_network_config.h"

#include "model/json_fields.h"

#include <stdexcept>
#include <utility>
#include <vector>

namespace colmapx {

RotationNetworkConfig RotationNetworkConfig::Paper() { return RotationNetworkConfig(); }

RotationNetworkConfig RotationNetworkConfig::Compact() {
  RotationNetworkConfig config;
  config.preset = "compact";
  // Measured (model/README.md): 8 x 8 tokens per image make the attention cheap enough for 100k pair-steps
  // in under 2 h on 2 cores; the widths go to the tokens and the backbone instead.
  config.stem_channels = 32;
  config.stage_planes = {24, 48, 96};
  config.stage_blocks = {1, 2, 2};
  config.feature_channels = 96;
  config.upsampling_stages = 0;
  config.model_dim = 96;
  config.decoder0_layers = 1;
  config.decoder_ffn_dim = 192;
  config.encoder_layers = 2;
  config.encoder_ffn_dim = 288;
  config.cascade_layers = 1;
  config.head_hidden_dim = 96;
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
  // The upper limits are far above any trained network's and keep a damaged sidecar from asking for
  // gigabytes before the weights fail to load.
  const auto in_range = [&](int value, int most, const std::string& name) {
    require(value > 0 && value <= most, name + " must be in [1, " + std::to_string(most) + "], not " +
                                            std::to_string(value));
  };
  in_range(image_size, kMaxImageSize, "image_size");
  require(image_size % 16 == 0, "image_size must be a positive multiple of 16");
  const std::pair<int, const char*> widths[] = {{stem_channels, "stem_channels"},     {feature_channels, "feature_channels"},
                                                {model_dim, "model_dim"},             {decoder_ffn_dim, "decoder_ffn_dim"},
                                                {encoder_ffn_dim, "encoder_ffn_dim"}, {head_hidden_dim, "head_hidden_dim"}};
  for (const auto& [value, name] : widths) in_range(value, kMaxWidth, name);
  const std::pair<int, const char*> counts[] = {{decoder0_layers, "decoder0_layers"}, {encoder_layers, "encoder_layers"},
                                                {cascade_layers, "cascade_layers"},   {num_heads, "num_heads"}};
  for (const auto& [value, name] : counts) in_range(value, kMaxLayers, name);
  for (int k = 0; k < 3; ++k) {
    in_range(stage_planes[k], kMaxWidth, "stage_planes");
    in_range(stage_blocks[k], kMaxLayers, "stage_blocks");
  }
  require(model_dim % 2 == 0, "model_dim must be even (two positional tables of model_dim / 2)");
  require(model_dim % num_heads == 0, "model_dim must be divisible by num_heads");
  require(dropout >= 0.0 && dropout < 1.0, "dropout must be in [0, 1)");
  require(upsampling_stages >= 0 && upsampling_stages <= 2, "upsampling_stages must be 0, 1 or 2");
  require(positional_init == "normal" || positional_init == "sinusoid",
          "positional_init must be normal or sinusoid, not '" + positional_init + "'");
  require(attention_init == "default" || attention_init == "identity",
          "attention_init must be default or identity, not '" + attention_init + "'");
  require(positional_init_scale > 0.0 && positional_init_scale <= 10.0, "positional_init_scale must be in (0, 10]");
  require(positional_init != "sinusoid" || model_dim % 4 == 0,
          "positional_init sinusoid needs model_dim divisible by 4 (a sine and a cosine per frequency and axis)");
  require(head == "quaternion" || head == "yaw_pitch_bins",
          "head must be quaternion or yaw_pitch_bins, not '" + head + "'");
  require(angle_bins >= 2 * kYawPitchRefinementHalfWindow + 1 && angle_bins <= 3600,
          "angle_bins must be in [" + std::to_string(2 * kYawPitchRefinementHalfWindow + 1) + ", 3600]");
}

}  // namespace colmapx

namespace colmapx {
namespace {

// One list of the fields, used by both directions of the JSON conversion.
template <typename Config, typename Visit>
void VisitFields(Config& config, Visit visit) {
  visit("preset", config.preset);
  visit("image_size", config.image_size);
  visit("stem_channels", config.stem_channels);
  visit("stage_planes", config.stage_planes);
  visit("stage_blocks", config.stage_blocks);
  visit("feature_channels", config.feature_channels);
  visit("upsampling_stages", config.upsampling_stages);
  visit("model_dim", config.model_dim);
  visit("positional_init", config.positional_init);
  visit("positional_init_scale", config.positional_init_scale);
  visit("attention_init", config.attention_init);
  visit("match_displacement", config.match_displacement);
  visit("num_heads", config.num_heads);
  visit("dropout", config.dropout);
  visit("decoder0_layers", config.decoder0_layers);
  visit("decoder_ffn_dim", config.decoder_ffn_dim);
  visit("encoder_layers", config.encoder_layers);
  visit("encoder_ffn_dim", config.encoder_ffn_dim);
  visit("cascade_layers", config.cascade_layers);
  visit("head_hidden_dim", config.head_hidden_dim);
  visit("head", config.head);
  visit("angle_bins", config.angle_bins);
}

}  // namespace

nlohmann::json RotationNetworkConfig::ToJson() const {
  nlohmann::json json;
  VisitFields(*this, [&](const char* name, const auto& value) { json[name] = value; });
  return json;
}

RotationNetworkConfig RotationNetworkConfig::FromJson(const nlohmann::json& json, const RotationNetworkConfig& base) {
  if (!json.is_object()) throw std::invalid_argument("rotation network config: expected a JSON object");
  RotationNetworkConfig config = base;
  size_t known = 0;
  VisitFields(config, [&](const char* name, auto& value) {
    if (!json.contains(name)) return;
    ++known;
    try {
      ReadJsonField(json.at(name), &value);
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(std::string("rotation network config: field '") + name +
                                  "' has the wrong type: " + json.at(name).dump());
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument(std::string("rotation network config: field '") + name + "': " + error.what());
    }
  });
  if (known != json.size()) {
    for (const auto& item : json.items()) {
      if (!RotationNetworkConfig().ToJson().contains(item.key())) {
        throw std::invalid_argument("rotation network config: unknown field '" + item.key() + "'");
      }
    }
  }
  return config;
}

RotationNetworkConfig RotationNetworkConfig::FromSpec(const std::string& spec) {
  const size_t colon = spec.find(':');
  RotationNetworkConfig config = FromPreset(spec.substr(0, colon));
  if (colon == std::string::npos) return config;
  nlohmann::json overrides = nlohmann::json::object();
  // Split at commas outside brackets, so that arrays such as stage_planes=[24,48,96] stay whole.
  std::vector<std::string> fields(1);
  int depth = 0;
  for (const char c : spec.substr(colon + 1)) {
    depth += (c == '[') - (c == ']');
    if (c == ',' && depth == 0) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (const std::string& field : fields) {
    const size_t equals = field.find('=');
    if (equals == std::string::npos)
      throw std::invalid_argument("rotation network spec: expected field=value, got '" + field + "'");
    const std::string value = field.substr(equals + 1);
    try {
      overrides[field.substr(0, equals)] = nlohmann::json::parse(value);
    } catch (const nlohmann::json::exception&) {
      overrides[field.substr(0, equals)] = value;  // a bare string
    }
  }
  config = FromJson(overrides, config);
  config.Check();
  return config;
}

}  // namespace colmapx
