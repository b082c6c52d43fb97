#include "model/transformer_layers.h"

#include "model/fast_dropout.h"
#include "model/multihead_attention.h"

namespace colmapx {
namespace {

std::pair<torch::Tensor, torch::Tensor> DecoderLayerForward(torch::nn::TransformerDecoderLayerImpl& layer,
                                                            torch::Tensor x, const torch::Tensor& memory,
                                                            bool cross_attention_weights) {
  const torch::Tensor self_attended = MultiheadAttentionForward(*layer.self_attn, x, x).first;
  x = LayerNormInFloat(*layer.norm1, x + FastDropout(*layer.dropout1, self_attended));
  auto [attended, weights] = MultiheadAttentionForward(
      *layer.multihead_attn, x, memory, cross_attention_weights ? AttentionWeights::kPerHead : AttentionWeights::kNone);
  x = LayerNormInFloat(*layer.norm2, x + FastDropout(*layer.dropout2, attended));
  x = LayerNormInFloat(
      *layer.norm3,
      x + FastDropout(*layer.dropout3, layer.linear2(FastDropout(*layer.dropout, torch::relu(layer.linear1(x))))));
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
