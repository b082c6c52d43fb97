// The forward of torch::nn::MultiheadAttention, step for step as LibTorch 1.13's
// multi_head_attention_forward computes it for the attention layers built here (one embedding size for
// query, key and value; key = value; no bias_k / bias_v, zero attention or padding mask), with one change:
// the attention weights' dropout is model/fast_dropout.h's. In eval mode the result is LibTorch's, bit for bit.
#pragma once

#include <utility>

#include <torch/torch.h>

namespace colmapx {

enum class AttentionWeights { kNone, kAveragedOverHeads, kPerHead };

// query (L, B, D), memory (S, B, D): the memory is both key and value; pass the query itself for
// self-attention. attention_mask: (L, S), added to the logits. Returns the attended (L, B, D) and, as
// asked, the weights after dropout (B, L, S) or (B, H, L, S), as LibTorch returns them.
std::pair<torch::Tensor, torch::Tensor> MultiheadAttentionForward(
    torch::nn::MultiheadAttentionImpl& attention, const torch::Tensor& query, const torch::Tensor& memory,
    AttentionWeights weights = AttentionWeights::kNone, const torch::Tensor& attention_mask = torch::Tensor());

}  // namespace colmapx
