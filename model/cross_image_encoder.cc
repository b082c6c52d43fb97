#include "model/cross_image_encoder.h"

#include <limits>

#include "model/fast_dropout.h"
#include "model/multihead_attention.h"
#include "model/transformer_layers.h"

namespace colmapx {

CrossImageEncoderLayerImpl::CrossImageEncoderLayerImpl(int model_dim, int num_heads, int ffn_dim, double dropout) {
  attention = register_module(
      "attention",
      torch::nn::MultiheadAttention(torch::nn::MultiheadAttentionOptions(model_dim, num_heads).dropout(dropout)));
  linear1 = register_module("linear1", torch::nn::Linear(model_dim, ffn_dim));
  linear2 = register_module("linear2", torch::nn::Linear(ffn_dim, model_dim));
  norm1 = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({model_dim})));
  norm2 = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({model_dim})));
  dropout_attention = register_module("dropout_attention", torch::nn::Dropout(dropout));
  dropout_ffn = register_module("dropout_ffn", torch::nn::Dropout(dropout));
  dropout_out = register_module("dropout_out", torch::nn::Dropout(dropout));
}

torch::Tensor CrossImageEncoderLayerImpl::AfterAttention(const torch::Tensor& tokens, const torch::Tensor& attended) {
  const torch::Tensor x = LayerNormInFloat(*norm1, tokens + FastDropout(*dropout_attention, attended));
  return LayerNormInFloat(*norm2,
                          x + FastDropout(*dropout_out, linear2(FastDropout(*dropout_ffn, torch::relu(linear1(x))))));
}

std::pair<torch::Tensor, torch::Tensor> CrossImageEncoderLayerImpl::forward(const torch::Tensor& tokens1,
                                                                            const torch::Tensor& tokens2) {
  const torch::Tensor attended1 = MultiheadAttentionForward(*attention, tokens1, tokens2).first;
  const torch::Tensor attended2 = MultiheadAttentionForward(*attention, tokens2, tokens1).first;
  return {AfterAttention(tokens1, attended1), AfterAttention(tokens2, attended2)};
}

torch::Tensor CrossImageEncoderLayerImpl::ForwardMasked(const torch::Tensor& tokens,
                                                        const torch::Tensor& attention_mask) {
  const torch::Tensor attended =
      MultiheadAttentionForward(*attention, tokens, tokens, AttentionWeights::kNone, attention_mask).first;
  return AfterAttention(tokens, attended);
}

std::pair<torch::Tensor, torch::Tensor> CrossImageEncoderLayerImpl::AttentionWeights(const torch::Tensor& tokens1,
                                                                                     const torch::Tensor& tokens2) {
  return {MultiheadAttentionForward(*attention, tokens1, tokens2, AttentionWeights::kAveragedOverHeads).second,
          MultiheadAttentionForward(*attention, tokens2, tokens1, AttentionWeights::kAveragedOverHeads).second};
}

CrossImageEncoderImpl::CrossImageEncoderImpl(int num_layers, int model_dim, int num_heads, int ffn_dim,
                                             double dropout) {
  layers = register_module("layers", torch::nn::ModuleList());
  for (int k = 0; k < num_layers; ++k) {
    layers->push_back(CrossImageEncoderLayer(model_dim, num_heads, ffn_dim, dropout));
  }
}

std::pair<torch::Tensor, torch::Tensor> CrossImageEncoderImpl::forward(torch::Tensor tokens1, torch::Tensor tokens2) {
  for (const auto& layer : *layers) {
    std::tie(tokens1, tokens2) = layer->as<CrossImageEncoderLayer>()->forward(tokens1, tokens2);
  }
  return {tokens1, tokens2};
}

torch::Tensor CrossImageEncoderImpl::ForwardMasked(torch::Tensor tokens, int tokens_per_image) {
  const torch::Tensor mask = CrossImageAttentionMask(tokens_per_image).to(tokens.device(), tokens.scalar_type());
  for (const auto& layer : *layers) tokens = layer->as<CrossImageEncoderLayer>()->ForwardMasked(tokens, mask);
  return tokens;
}

std::vector<std::pair<torch::Tensor, torch::Tensor>> CrossImageEncoderImpl::AttentionWeights(torch::Tensor tokens1,
                                                                                             torch::Tensor tokens2) {
  std::vector<std::pair<torch::Tensor, torch::Tensor>> weights;
  for (const auto& layer : *layers) {
    auto* encoder_layer = layer->as<CrossImageEncoderLayer>();
    weights.push_back(encoder_layer->AttentionWeights(tokens1, tokens2));
    std::tie(tokens1, tokens2) = encoder_layer->forward(tokens1, tokens2);
  }
  return weights;
}

torch::Tensor CrossImageAttentionMask(int tokens_per_image) {
  const int n = tokens_per_image;
  torch::Tensor mask = torch::zeros({2 * n, 2 * n});
  const float blocked = -std::numeric_limits<float>::infinity();
  mask.slice(0, 0, n).slice(1, 0, n).fill_(blocked);
  mask.slice(0, n, 2 * n).slice(1, n, 2 * n).fill_(blocked);
  return mask;
}

}  // namespace colmapx
