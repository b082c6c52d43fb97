#include "model/multihead_attention.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "model/fast_dropout.h"

namespace colmapx {

std::pair<torch::Tensor, torch::Tensor> MultiheadAttentionForward(torch::nn::MultiheadAttentionImpl& attention,
                                                                  const torch::Tensor& query,
                                                                  const torch::Tensor& memory, AttentionWeights weights,
                                                                  const torch::Tensor& attention_mask) {
  namespace F = torch::nn::functional;
  const auto& options = attention.options;
  if (!attention._qkv_same_embed_dim || attention.bias_k.defined() || options.add_zero_attn()) {
    throw std::invalid_argument(
        "MultiheadAttentionForward: only one embedding size, no bias_k / bias_v, no zero attention");
  }
  const int64_t target_length = query.size(0), batch = query.size(1), dim = query.size(2);
  const int64_t heads = options.num_heads(), head_dim = dim / heads;
  const torch::Tensor& w = attention.in_proj_weight;
  const torch::Tensor& b = attention.in_proj_bias;
  torch::Tensor q, k, v;
  if (query.is_same(memory)) {
    const std::vector<torch::Tensor> qkv = F::linear(query, w, b).chunk(3, -1);
    q = qkv[0], k = qkv[1], v = qkv[2];
  } else {
    q = F::linear(query, w.slice(0, 0, dim), b.defined() ? b.slice(0, 0, dim) : b);
    const std::vector<torch::Tensor> kv =
        F::linear(memory, w.slice(0, dim), b.defined() ? b.slice(0, dim) : b).chunk(2, -1);
    k = kv[0], v = kv[1];
  }
  q = q * (1 / std::sqrt(head_dim));
  q = q.contiguous().view({target_length, batch * heads, head_dim}).transpose(0, 1);
  k = k.contiguous().view({-1, batch * heads, head_dim}).transpose(0, 1);
  v = v.contiguous().view({-1, batch * heads, head_dim}).transpose(0, 1);
  const int64_t source_length = k.size(1);
  torch::Tensor logits = torch::bmm(q, k.transpose(1, 2));
  if (attention_mask.defined()) logits += attention_mask.unsqueeze(0);
  const torch::Tensor attended_weights =
      FastDropout(F::softmax(logits, F::SoftmaxFuncOptions(-1)), options.dropout(), attention.is_training());
  torch::Tensor attended =
      torch::bmm(attended_weights, v).transpose(0, 1).contiguous().view({target_length, batch, dim});
  attended = F::linear(attended, attention.out_proj->weight, attention.out_proj->bias);
  if (weights == AttentionWeights::kNone) return {attended, torch::Tensor()};
  torch::Tensor per_head = attended_weights.view({batch, heads, target_length, source_length});
  if (weights == AttentionWeights::kPerHead) return {attended, per_head};
  return {attended, per_head.sum(1) / heads};
}

}  // namespace colmapx
