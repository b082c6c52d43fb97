// The cascaded-attention relative-rotation network (Dekel, Keller, Cadik, "Estimating Extreme 3D Image
// Rotations using Cascaded Attention", CVPR 2024):
//   Siamese ResUNet -> 1x1 projection + learned 2-D positional encoding -> Decoder-0 (weight-shared; each
//   image's tokens query the other's) -> + a learned image-identity embedding -> concatenated tokens through the
//   cross-image Transformer encoder (within-image attention masked) -> Decoder-1 (tokens refined by a learned
//   quaternion query) and Decoder-2 (the query refined by the tokens) -> 2-layer MLP -> 4 -> normalize.
// The output is cam2_from_cam1 = R2 R1^T in COLMAP camera axes as a unit quaternion (w, x, y, z); its
// sign is arbitrary (the loss and every comparison are sign-invariant). Modules are sequence-first
// (tokens, batch, dim), as LibTorch 1.13's Transformer layers.
#pragma once

#include <torch/torch.h>

#include "model/cross_image_encoder.h"
#include "model/positional_encoding.h"
#include "model/resunet_backbone.h"
#include "model/rotation_network_config.h"

namespace colmapx {

// (side * side, 2): the token centres, x then y, in [-1, 1], row-major as FeatureMapToTokens.
torch::Tensor TokenCentres(int side, const torch::TensorOptions& options);
// Per token and head, where its attention lands: the weighted mean of the other image's token centres
// minus its own centre (x, y), and the weighted spread around that mean. (B, H, N, N) -> (N, B, H * 3).
torch::Tensor MatchDisplacement(const torch::Tensor& attention_weights, int side);

struct RotationNetworkImpl : torch::nn::Module {
  explicit RotationNetworkImpl(const RotationNetworkConfig& config);

  // Per image, computed once and reusable for every pair: backbone, projection, positional encoding.
  // (B, 3, S, S) ImageNet-normalized -> (N, B, D) tokens.
  torch::Tensor Embed(const torch::Tensor& images);
  // The pair head on two images' embeddings -> (B, 4) unit quaternions, decoded from the bins with head
  // "yaw_pitch_bins". `masked_encoder` computes the encoder in its plain masked 2N x 2N form (same result,
  // for tests and benchmarks).
  torch::Tensor PairHead(const torch::Tensor& tokens1, const torch::Tensor& tokens2, bool masked_encoder = false);
  // What the head computes before decoding, as the loss takes it: (B, 4) unit quaternions, or (B, 3,
  // angle_bins) logits of (yaw2 - yaw1, pitch1, pitch2).
  // `stop_matching_gradient`, for training: (B) bool; the samples it marks pass no gradient back through
  // Decoder-0's output, so they train the encoder, the cascade and the head but not the matching (backbone,
  // projection, positions, Decoder-0). The forward values are the same.
  torch::Tensor PairOutput(const torch::Tensor& tokens1, const torch::Tensor& tokens2, bool masked_encoder = false,
                           const torch::Tensor& stop_matching_gradient = {});
  // The refined quaternion query the head reads, (B, D): everything of PairOutput but the head.
  torch::Tensor PairFeatures(const torch::Tensor& tokens1, const torch::Tensor& tokens2, bool masked_encoder = false,
                             const torch::Tensor& stop_matching_gradient = {});
  // The head on those features: PairOutput = HeadOutput(PairFeatures(...)).
  torch::Tensor HeadOutput(const torch::Tensor& features);
  torch::Tensor ForwardOutput(const torch::Tensor& images1, const torch::Tensor& images2,
                              const torch::Tensor& stop_matching_gradient = {});
  torch::Tensor forward(const torch::Tensor& images1, const torch::Tensor& images2);  // (B, 4) quaternions
  // Decoder-0 in both directions plus the image identities: the tokens the encoder reads, (N, B, D) each.
  std::pair<torch::Tensor, torch::Tensor> DecodeAgainstEachOther(const torch::Tensor& tokens1,
                                                                 const torch::Tensor& tokens2);
  // Decoder-0 of `tokens` against `memory`, plus (config.match_displacement) each token's embedded match
  // displacement from its last cross-attention.
  torch::Tensor Decode0(const torch::Tensor& tokens, const torch::Tensor& memory);
  // The cross-image encoder's attention weights per layer for a pair (CrossImageEncoderImpl::AttentionWeights).
  std::vector<std::pair<torch::Tensor, torch::Tensor>> EncoderAttention(const torch::Tensor& images1,
                                                                        const torch::Tensor& images2);
  // For bf16 inference: every stage after the embedding (decoders, encoder, query, head) cast to `dtype`
  // and run in it without autocast (under autocast they run in fp32; at 32 x 32 tokens their attention is
  // most of the time), except the LayerNorms, which keep fp32 parameters and run in fp32
  // (transformer_layers.h). The pair head's output stays fp32. Inference only: the cast weights are not
  // trainable masters.
  void CastPairStagesTo(torch::ScalarType dtype);

  RotationNetworkConfig config;
  ResUNetBackbone backbone{nullptr};
  torch::nn::Conv2d projection{nullptr};
  LearnedPositionalEncoding2d positional_encoding{nullptr};
  torch::nn::TransformerDecoder decoder0{nullptr};
  torch::nn::Linear match_embedding{nullptr};  // with config.match_displacement: (heads x 3) -> D
  torch::Tensor image_identity;                // learned, (2, 1, 1, D): added to image 1's and image 2's decoded tokens
  CrossImageEncoder encoder{nullptr};
  torch::Tensor quaternion_query;  // learned, (1, 1, 4)
  torch::nn::Linear query_embedding{nullptr};
  torch::nn::TransformerDecoder decoder1{nullptr}, decoder2{nullptr};
  torch::nn::Linear head1{nullptr}, head2{nullptr};
};
TORCH_MODULE(RotationNetwork);

}  // namespace colmapx
