#include "model/rotation_network.h"

#include "model/mixed_precision.h"
#include "model/transformer_layers.h"
#include "model/yaw_pitch_bins.h"

namespace colmapx {
namespace {

torch::nn::TransformerDecoder Decoder(const RotationNetworkConfig& config, int num_layers) {
  const auto layer = torch::nn::TransformerDecoderLayerOptions(config.model_dim, config.num_heads)
                         .dim_feedforward(config.decoder_ffn_dim)
                         .dropout(config.dropout);
  return torch::nn::TransformerDecoder(
      torch::nn::TransformerDecoderOptions(torch::nn::TransformerDecoderLayer(layer), num_layers));
}

// Query and key projections = identity: each head's logit is the scaled dot product of its slice of the
// two tokens.
void InitializeQueryAndKeyAsIdentity(torch::nn::MultiheadAttentionImpl& attention, int model_dim) {
  torch::NoGradGuard no_grad;
  const torch::Tensor identity = torch::eye(model_dim);
  attention.in_proj_weight.slice(0, 0, model_dim).copy_(identity);
  attention.in_proj_weight.slice(0, model_dim, 2 * model_dim).copy_(identity);
}

}  // namespace

torch::Tensor TokenCentres(int side, const torch::TensorOptions& options) {
  const torch::Tensor centres = (torch::arange(side, options) + 0.5) / side * 2.0 - 1.0;
  const std::vector<torch::Tensor> grid = torch::meshgrid({centres, centres}, "ij");  // rows, columns
  return torch::stack({grid[1].flatten(), grid[0].flatten()}, 1);
}

torch::Tensor MatchDisplacement(const torch::Tensor& weights, int side) {
  const torch::Tensor centres = TokenCentres(side, weights.options());  // (S, 2) = (N, 2)
  const torch::Tensor mean = torch::matmul(weights, centres);           // (B, H, N, 2)
  const torch::Tensor second_moment = torch::matmul(weights, centres.pow(2).sum(1, true));
  const torch::Tensor spread = (second_moment - mean.pow(2).sum(-1, true)).clamp_min(0.0);
  const torch::Tensor features = torch::cat({mean - centres, spread}, -1);  // (B, H, N, 3)
  return features.permute({2, 0, 1, 3}).flatten(2);
}

RotationNetworkImpl::RotationNetworkImpl(const RotationNetworkConfig& network_config) : config(network_config) {
  config.Check();
  backbone = register_module("backbone", ResUNetBackbone(config));
  projection = register_module(
      "projection", torch::nn::Conv2d(torch::nn::Conv2dOptions(config.feature_channels, config.model_dim, 1)));
  positional_encoding =
      register_module("positional_encoding",
                      LearnedPositionalEncoding2d(config.FeatureSize(), config.FeatureSize(), config.model_dim,
                                                  config.positional_init == "sinusoid", config.positional_init_scale));
  decoder0 = register_module("decoder0", Decoder(config, config.decoder0_layers));
  if (config.match_displacement) {
    match_embedding = register_module("match_embedding", torch::nn::Linear(3 * config.num_heads, config.model_dim));
  }
  image_identity = register_parameter("image_identity", torch::randn({2, 1, 1, config.model_dim}));
  encoder = register_module("encoder", CrossImageEncoder(config.encoder_layers, config.model_dim, config.num_heads,
                                                         config.encoder_ffn_dim, config.dropout));
  quaternion_query = register_parameter("quaternion_query", torch::randn({1, 1, 4}));
  query_embedding = register_module("query_embedding", torch::nn::Linear(4, config.model_dim));
  decoder1 = register_module("decoder1", Decoder(config, config.cascade_layers));
  decoder2 = register_module("decoder2", Decoder(config, config.cascade_layers));
  head1 = register_module("head1", torch::nn::Linear(config.model_dim, config.head_hidden_dim));
  head2 = register_module(
      "head2", torch::nn::Linear(config.head_hidden_dim, config.UsesYawPitchBins() ? 3 * config.angle_bins : 4));
  if (config.attention_init == "identity") {
    for (const auto& layer : *decoder0->layers) {
      auto* decoder_layer = layer->as<torch::nn::TransformerDecoderLayerImpl>();
      InitializeQueryAndKeyAsIdentity(*decoder_layer->self_attn, config.model_dim);
      InitializeQueryAndKeyAsIdentity(*decoder_layer->multihead_attn, config.model_dim);
    }
    for (const auto& layer : *encoder->layers) {
      InitializeQueryAndKeyAsIdentity(*layer->as<CrossImageEncoderLayer>()->attention, config.model_dim);
    }
  }
}

torch::Tensor RotationNetworkImpl::Embed(const torch::Tensor& images) {
  return FeatureMapToTokens(projection(backbone(images))) + positional_encoding();
}

std::pair<torch::Tensor, torch::Tensor> RotationNetworkImpl::DecodeAgainstEachOther(const torch::Tensor& tokens1,
                                                                                    const torch::Tensor& tokens2) {
  // Decoder-0, one set of weights for both directions: each image's tokens query the other's.
  // Then which image each token came from: every later stage treats the tokens as a set, so without this
  // the output would be the same for (I1, I2) and (I2, I1) and could not tell R from R^-1.
  return {Decode0(tokens1, tokens2) + image_identity[0], Decode0(tokens2, tokens1) + image_identity[1]};
}

torch::Tensor RotationNetworkImpl::Decode0(const torch::Tensor& tokens, const torch::Tensor& memory) {
  if (!config.match_displacement) return DecoderForward(*decoder0, tokens, memory);
  torch::Tensor x = tokens, weights;
  for (const auto& layer : *decoder0->layers) {
    std::tie(x, weights) =
        DecoderLayerWithCrossAttention(*layer->as<torch::nn::TransformerDecoderLayerImpl>(), x, memory);
  }
  return x + match_embedding(MatchDisplacement(weights, config.FeatureSize()));
}

torch::Tensor RotationNetworkImpl::PairHead(const torch::Tensor& tokens1, const torch::Tensor& tokens2,
                                            bool masked_encoder) {
  const torch::Tensor output = PairOutput(tokens1, tokens2, masked_encoder);
  return config.UsesYawPitchBins() ? DecodeYawPitchBins(output) : output;
}

torch::Tensor RotationNetworkImpl::PairFeatures(const torch::Tensor& input_tokens1, const torch::Tensor& input_tokens2,
                                                bool masked_encoder, const torch::Tensor& stop_matching_gradient) {
  // LibTorch 1.13's CPU LayerNorm has no kernel for bf16 input with fp32 weights, and autocast does not cast
  // for it: under bf16 autocast only the backbone runs in bf16, these stages in their weights' type (fp32,
  // or bf16 after CastPairStagesTo for inference).
  const AutocastGuard fp32(Precision::kFloat32);
  const torch::ScalarType dtype = image_identity.scalar_type();  // kFloat32 unless CastPairStagesTo
  const torch::Tensor tokens1 = input_tokens1.to(dtype), tokens2 = input_tokens2.to(dtype);
  auto [decoded1, decoded2] = DecodeAgainstEachOther(tokens1, tokens2);
  if (stop_matching_gradient.defined()) {
    const torch::Tensor stop = stop_matching_gradient.view({1, -1, 1});
    decoded1 = torch::where(stop, decoded1.detach(), decoded1);
    decoded2 = torch::where(stop, decoded2.detach(), decoded2);
  }
  torch::Tensor encoded;
  if (masked_encoder) {
    encoded = encoder->ForwardMasked(torch::cat({decoded1, decoded2}, 0), config.TokensPerImage());
  } else {
    const auto [encoded1, encoded2] = encoder(decoded1, decoded2);
    encoded = torch::cat({encoded1, encoded2}, 0);
  }
  const int64_t batch = tokens1.size(1);
  const torch::Tensor query = query_embedding(quaternion_query).expand({1, batch, config.model_dim});
  const torch::Tensor refined_tokens = DecoderForward(*decoder1, encoded, query);
  return DecoderForward(*decoder2, query, refined_tokens).squeeze(0);
}

torch::Tensor RotationNetworkImpl::HeadOutput(const torch::Tensor& features) {
  const AutocastGuard fp32(Precision::kFloat32);
  const torch::Tensor raw = head2(torch::relu(head1(features))).to(torch::kFloat32);
  if (config.UsesYawPitchBins()) return raw.view({features.size(0), 3, config.angle_bins});
  return raw / raw.norm(2, 1, true).clamp_min(1e-12);
}

torch::Tensor RotationNetworkImpl::PairOutput(const torch::Tensor& tokens1, const torch::Tensor& tokens2,
                                              bool masked_encoder, const torch::Tensor& stop_matching_gradient) {
  return HeadOutput(PairFeatures(tokens1, tokens2, masked_encoder, stop_matching_gradient));
}

torch::Tensor RotationNetworkImpl::ForwardOutput(const torch::Tensor& images1, const torch::Tensor& images2,
                                                 const torch::Tensor& stop_matching_gradient) {
  return PairOutput(Embed(images1), Embed(images2), /*masked_encoder=*/false, stop_matching_gradient);
}

torch::Tensor RotationNetworkImpl::forward(const torch::Tensor& images1, const torch::Tensor& images2) {
  return PairHead(Embed(images1), Embed(images2));
}

void RotationNetworkImpl::CastPairStagesTo(torch::ScalarType dtype) {
  torch::NoGradGuard no_grad;
  std::vector<torch::nn::Module*> stages = {
      decoder0.get(), encoder.get(), query_embedding.get(), decoder1.get(), decoder2.get(), head1.get(), head2.get()};
  if (match_embedding) stages.push_back(match_embedding.get());
  for (torch::nn::Module* stage : stages) {
    for (const auto& module : stage->modules()) {
      if (module->as<torch::nn::LayerNormImpl>()) continue;  // LayerNormInFloat runs them in fp32
      for (auto& parameter : module->parameters(/*recurse=*/false)) parameter.set_data(parameter.to(dtype));
    }
  }
  image_identity.set_data(image_identity.to(dtype));
  quaternion_query.set_data(quaternion_query.to(dtype));
}

std::vector<std::pair<torch::Tensor, torch::Tensor>> RotationNetworkImpl::EncoderAttention(
    const torch::Tensor& images1, const torch::Tensor& images2) {
  const auto [decoded1, decoded2] = DecodeAgainstEachOther(Embed(images1), Embed(images2));
  return encoder->AttentionWeights(decoded1, decoded2);
}

}  // namespace colmapx
