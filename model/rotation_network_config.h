// Every size of the cascaded-attention rotation network (Dekel, Keller, Cadik, CVPR 2024) is a field
// here; `Paper()` is the paper's configuration, `Compact()` a smaller one for CPU training.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace colmapx {

// The field of view of the crops every network here is trained on and takes (the weights' sidecar records
// it as input.fov_deg), degrees.
constexpr double kNetworkFovDeg = 90.0;

// Bins on either side of the most likely one that the yaw / pitch bins' sub-bin refinement averages over
// (model/yaw_pitch_bins.h).
constexpr int kYawPitchRefinementHalfWindow = 2;

struct RotationNetworkConfig {
  std::string preset = "paper";
  int image_size = 128;  // input crops are image_size x image_size, 90 deg FoV

  // Cai et al.'s ResUNet: 7x7/2 conv + max pool, three stages of pre-activation bottlenecks, two
  // bilinear-upsample stages back to stride 4, 1x1 output conv.
  int stem_channels = 64;
  std::array<int, 3> stage_planes = {64, 128, 256};  // bottleneck widths (outputs 4x)
  std::array<int, 3> stage_blocks = {3, 3, 3};
  int feature_channels = 128;  // C: backbone output channels
  // Bilinear-upsample stages after the stride-16 encoder: 2 gives Cai's stride 4 (32 x 32 tokens at 128 px),
  // 1 gives stride 8 (16 x 16), 0 stride 16. The attention cost grows with the square of the tokens.
  int upsampling_stages = 2;

  int model_dim = 128;  // after the 1x1 projection; the learned 2-D positional encoding has model_dim / 2 per axis
  // How the learned positions start: "normal" (N(0, 1) per entry, LibTorch's embedding default) or
  // "sinusoid" (sines and cosines of the row and column at geometric frequencies, DETR's fixed encoding),
  // whose low frequencies are nearly linear in the position, so that a displacement between two tokens is
  // readable from the start. Initialization only: trained weights load over it.
  std::string positional_init = "normal";
  // ... times this. The positions and the features share every attention logit; with positions of N(0, 1)
  // and projected features of about 0.5 the logits start mostly position against position.
  double positional_init_scale = 1.0;
  // How the cross-image stages' attention (Decoder-0 and the encoder) starts: "default" (LibTorch's
  // Xavier-uniform query, key and value projections) or "identity" (query and key projections start as the
  // identity, so that each head's logits start as the dot products of the two tokens: similar tokens
  // attend to each other from the first step, as a correlation volume compares them; values as default).
  std::string attention_init = "default";
  // Decoder-0 also hands each token where its cross-attention lands in the other image: per head, the
  // attention-weighted mean token position there minus the token's own, and the spread around it, embedded
  // by a linear layer and added to the decoded token. A first-order path from matching to the rotation,
  // as a correlation volume has; off in the paper's network.
  bool match_displacement = false;
  int num_heads = 4;
  double dropout = 0.1;

  int decoder0_layers = 4;  // weight-shared cross-decoding of each image's tokens against the other's
  int decoder_ffn_dim = 512;
  int encoder_layers = 2;  // cross-image Transformer encoder (within-image attention masked)
  int encoder_ffn_dim = 768;
  int cascade_layers = 4;     // Decoder-1 (tokens refined by the query) and Decoder-2 (query refined by tokens)
  int head_hidden_dim = 128;  // 2-layer MLP -> 4 -> normalize, or -> 3 x angle_bins
  // "quaternion" (the paper's: a unit quaternion, the sign-invariant L2 loss) or "yaw_pitch_bins" (Cai et
  // al.'s gravity-factored output, model/yaw_pitch_bins.h: angle_bins classes each of the yaw difference and
  // the two pitches, cross-entropy).
  std::string head = "quaternion";
  int angle_bins = 72;

  bool UsesYawPitchBins() const { return head == "yaw_pitch_bins"; }

  int FeatureSize() const { return image_size * (1 << upsampling_stages) / 16; }  // tokens per side
  int TokensPerImage() const { return FeatureSize() * FeatureSize(); }

  static RotationNetworkConfig Paper();
  // Sized for a 2-core CPU: 100k pair-steps in under an hour, <= 20 ms/pair inference (model/README.md).
  static RotationNetworkConfig Compact();
  // Throws std::invalid_argument naming the preset when it is not "paper" or "compact".
  static RotationNetworkConfig FromPreset(const std::string& name);
  // Throws std::invalid_argument for sizes that cannot work (e.g. model_dim not divisible by heads) or are
  // beyond the limits below.
  void Check() const;
  static constexpr int kMaxImageSize = 1024, kMaxWidth = 8192, kMaxLayers = 64;

  // Every field by name (the weights sidecar stores this).
  nlohmann::json ToJson() const;
  // Starts from `base` and sets the fields `json` names; throws std::invalid_argument naming an unknown
  // field or a value of the wrong type.
  static RotationNetworkConfig FromJson(const nlohmann::json& json, const RotationNetworkConfig& base = Paper());
  // "PRESET" or "PRESET:field=value,field=value" (e.g. "compact:upsampling_stages=0,model_dim=96"), for
  // benchmarks and experiments.
  static RotationNetworkConfig FromSpec(const std::string& spec);
};

}  // namespace colmapx
