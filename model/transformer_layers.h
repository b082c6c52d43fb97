// LibTorch's post-norm TransformerDecoderLayer forward written out, for what its own forward cannot do:
// hand back the cross-attention's weights (the match displacement of rotation_network.h and the attention
// diagnostics of attention_correspondence.h), and run the LayerNorms in float32 when the layer runs in
// bfloat16. LibTorch 1.13's CPU LayerNorm has no vectorized bf16 kernel: on the paper network's 2 x 1024
// tokens a bf16 LayerNorm took 5.3 ms where converting to fp32 and back took 0.5 ms (one thread), and
// it takes no bf16 input with fp32 weights at all. Same parameters, same results in fp32.
#pragma once

#include <utility>

#include <torch/torch.h>

namespace colmapx {

// `norm` of `x` computed in float32 (with the norm's parameters in float32), returned in x's type.
torch::Tensor LayerNormInFloat(torch::nn::LayerNormImpl& norm, const torch::Tensor& x);

// One decoder layer: (output (N, B, D), cross-attention weights per head (B, H, N, S)).
std::pair<torch::Tensor, torch::Tensor> DecoderLayerWithCrossAttention(torch::nn::TransformerDecoderLayerImpl& layer,
                                                                       torch::Tensor x, const torch::Tensor& memory);
// The whole decoder, as TransformerDecoderImpl::forward without masks: (N, B, D).
torch::Tensor DecoderForward(torch::nn::TransformerDecoderImpl& decoder, torch::Tensor x, const torch::Tensor& memory);

}  // namespace colmapx
