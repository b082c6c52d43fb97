// LibTorch's post-norm TransformerDecoderLayer forward, with its cross-attention's weights beside the
// output: what the match displacement (rotation_network.h) and the attention diagnostics
// (attention_correspondence.h) read.
#pragma once

#include <utility>

#include <torch/torch.h>

namespace colmapx {

// (output (N, B, D), cross-attention weights per head (B, H, N, S)).
std::pair<torch::Tensor, torch::Tensor> DecoderLayerWithCrossAttention(torch::nn::TransformerDecoderLayerImpl& layer,
                                                                       torch::Tensor x, const torch::Tensor& memory);

}  // namespace colmapx
