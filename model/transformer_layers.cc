#include "model/transformer_layers.h"

namespace colmapx {
namespace {

std::pair<torch::Tensor, torch::Tensor> DecoderLayerForward(torch::nn::TransformerDecoderLayerImpl& layer,
                                                            torch::Tensor x, const torch::Tensor& memory,
                                                            bool cross_attention_weights) {
  const torch::Tensor self_attended = std::get<0>(layer.self_attn(x, x, x, torch::Tensor(), /*need_weights=*/false));
  x = LayerNormInFloat(*layer.norm1, x + layer.dropout1(self_attended));
  auto [attended, weights] = layer.multihead_attn(x, memory, memory, torch::Tensor(), cross_attention_weights,
                                                  torch::Tensor(), /*average_attn_weights=*/false);
  x = LayerNormInFloat(*layer.norm2, x + layer.dropout2(attended));
  x = LayerNormInFloat(*layer.norm3, x + layer.dropout3(layer.linear2(layer.dropout(torch::relu(layer.linear1(x))))));
  return {x, weights};
}

}  // namespace

torch::Tensor LayerNormInFloat(torch::nn::LayerNormImpl& norm, const torch::Tensor& x) {
  const auto& options = norm.options;
  if (x.scalar_type() == torch::kFloat32 && norm.weight.scalar_type() == torch::kFloat32) return norm.forward(x);
  return torch::layer_norm(x.to(torch::kFloat32), options.normalized_shape(), norm.weight.to(torch::kFloat32),
                           norm.bias.to(torch::kFloat32), options.eps())
      .to(x.scalar_type());
}

std::pair<torch::Tensor, torch::Tensor> DecoderLayerWithCrossAttention(torch::nn::TransformerDecoderLayerImpl& layer,
                                                                       torch::Tensor x, const torch::Tensor& memory) {
  return DecoderLayerForward(layer, std::move(x), memory, /*cross_attention_weights=*/true);
}

torch::Tensor DecoderForward(torch::nn::TransformerDecoderImpl& decoder, torch::Tensor x, const torch::Tensor& memory) {
  for (const auto& layer : *decoder.layers) {
    x = DecoderLayerForward(*layer->as<torch::nn::TransformerDecoderLayerImpl>(), std::move(x), memory,
                            /*cross_attention_weights=*/false)
            .first;
  }
  return x;
}

}  // namespace colmapx
