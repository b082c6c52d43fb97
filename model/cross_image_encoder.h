// The Transformer encoder over both images' tokens whose attention mask blocks every within-image term
// (the paper's eq. for the mask: -inf on both within-image blocks, 0 on the cross blocks). With that mask
// each token attends only to the other image's tokens, so a layer is computed as two N x N
// cross-attentions (image 1 -> image 2 and image 2 -> image 1, same weights) instead of one masked
// 2N x 2N attention: the same output with half the attention FLOPs and memory. The masked form is kept
// for tests and benchmarks. Post-norm layers with a ReLU feed-forward block, as PyTorch's.
#pragma once

#include <utility>
#include <vector>

#include <torch/torch.h>

namespace colmapx {

struct CrossImageEncoderLayerImpl : torch::nn::Module {
  CrossImageEncoderLayerImpl(int model_dim, int num_heads, int ffn_dim, double dropout);
  // tokens: (N, B, D) per image -> same shapes.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& tokens1, const torch::Tensor& tokens2);
  // tokens: (2N, B, D), image 1 first -> same shape; attention_mask (2N, 2N) with -inf within images.
  torch::Tensor ForwardMasked(const torch::Tensor& tokens, const torch::Tensor& attention_mask);
  // The layer's attention weights averaged over heads: (B, N, N) of image-1 queries over image-2 keys, and
  // of image-2 queries over image-1 keys; each row sums to 1.
  std::pair<torch::Tensor, torch::Tensor> AttentionWeights(const torch::Tensor& tokens1, const torch::Tensor& tokens2);

  torch::nn::MultiheadAttention attention{nullptr};
  torch::nn::Linear linear1{nullptr}, linear2{nullptr};
  torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr};
  torch::nn::Dropout dropout_attention{nullptr}, dropout_ffn{nullptr}, dropout_out{nullptr};

 private:
  torch::Tensor AfterAttention(const torch::Tensor& tokens, const torch::Tensor& attended);
};
TORCH_MODULE(CrossImageEncoderLayer);

struct CrossImageEncoderImpl : torch::nn::Module {
  CrossImageEncoderImpl(int num_layers, int model_dim, int num_heads, int ffn_dim, double dropout);
  std::pair<torch::Tensor, torch::Tensor> forward(torch::Tensor tokens1, torch::Tensor tokens2);
  // The plain masked form over the concatenated tokens (2N, B, D).
  torch::Tensor ForwardMasked(torch::Tensor tokens, int tokens_per_image);
  // Every layer's AttentionWeights, first layer first (the paper's Fig. 5 shows such maps).
  std::vector<std::pair<torch::Tensor, torch::Tensor>> AttentionWeights(torch::Tensor tokens1, torch::Tensor tokens2);

  torch::nn::ModuleList layers{nullptr};
};
TORCH_MODULE(CrossImageEncoder);

// (2N, 2N): -inf on the two within-image N x N blocks, 0 on the cross blocks.
torch::Tensor CrossImageAttentionMask(int tokens_per_image);

}  // namespace colmapx
