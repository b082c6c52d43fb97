// The cascaded-attention network's structure: shapes, the backbone's size against Cai et al.'s, the
// token layout, the cross-attention encoder against its masked form, unit outputs, and that training
// reaches every parameter (the released code never gave its transformers to the optimizer).
#include "model/rotation_network.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/quaternion_loss.h"
#include "model/quaternion_rows.h"
#include "model/transformer_layers.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

using testing::CountParameters;

TEST(RotationNetwork, BackboneMatchesCaiEtAl) {
  torch::manual_seed(0);
  ResUNetBackbone backbone(RotationNetworkConfig::Paper());
  // Cai et al.'s ResUNet with 128 output channels: 13.79 M parameters (their published count).
  EXPECT_NEAR(CountParameters(*backbone) / 1e6, 13.79, 0.01);
  backbone->eval();
  const torch::Tensor features = backbone(torch::randn({1, 3, 128, 128}));
  EXPECT_EQ(features.sizes(), torch::IntArrayRef({1, 128, 32, 32}));
  EXPECT_GE(features.min().item<double>(), -1.0);  // ELU output
}

TEST(RotationNetwork, CompactPresetHasCoarserTokens) {
  const RotationNetworkConfig compact = RotationNetworkConfig::Compact();
  EXPECT_EQ(compact.TokensPerImage(), 64);
  ResUNetBackbone backbone(compact);
  backbone->eval();
  EXPECT_EQ(backbone(torch::randn({1, 3, 128, 128})).sizes(), torch::IntArrayRef({1, 96, 8, 8}));
  RotationNetworkConfig bad = compact;
  bad.upsampling_stages = 3;
  EXPECT_THROW(bad.Check(), std::invalid_argument);
}

TEST(RotationNetwork, TokensAreRowMajorPositions) {
  // Channel c of position (r, w) holds 1000 c + 10 r + w; token k must be (r, w) = (k / W, k % W).
  const int64_t C = 3, H = 4, W = 5;
  torch::Tensor features = torch::empty({1, C, H, W});
  for (int64_t c = 0; c < C; ++c)
    for (int64_t r = 0; r < H; ++r)
      for (int64_t w = 0; w < W; ++w) features[0][c][r][w] = 1000 * c + 10 * r + w;
  const torch::Tensor tokens = FeatureMapToTokens(features);
  ASSERT_EQ(tokens.sizes(), torch::IntArrayRef({H * W, 1, C}));
  for (int64_t k = 0; k < H * W; ++k)
    for (int64_t c = 0; c < C; ++c) EXPECT_EQ(tokens[k][0][c].item<float>(), 1000 * c + 10 * (k / W) + k % W);
}

TEST(RotationNetwork, SinusoidPositionsStartAsSinesAndCosinesOfTheTokenCentre) {
  const int side = 8, dim = 96;
  LearnedPositionalEncoding2d positions(side, side, dim, /*sinusoid_init=*/true);
  const torch::Tensor encoding = positions();  // (64, 1, 96): rows' table, then columns'
  ASSERT_EQ(encoding.sizes(), torch::IntArrayRef({side * side, 1, dim}));
  const int k = 2 * side + 5;  // row 2, column 5
  for (int f = 0; f < dim / 4; ++f) {
    const double frequency = std::pow(10000.0, -2.0 * f / (dim / 2));
    const double row_angle = (2 + 0.5) / side * 2.0 * M_PI * frequency;
    const double column_angle = (5 + 0.5) / side * 2.0 * M_PI * frequency;
    EXPECT_NEAR(encoding[k][0][2 * f].item<double>(), std::sin(row_angle), 1e-6);
    EXPECT_NEAR(encoding[k][0][2 * f + 1].item<double>(), std::cos(row_angle), 1e-6);
    EXPECT_NEAR(encoding[k][0][dim / 2 + 2 * f].item<double>(), std::sin(column_angle), 1e-6);
    EXPECT_NEAR(encoding[k][0][dim / 2 + 2 * f + 1].item<double>(), std::cos(column_angle), 1e-6);
  }
  // Still learned: the tables are parameters.
  EXPECT_TRUE(positions->rows->weight.requires_grad());

  RotationNetworkConfig config = RotationNetworkConfig::Compact();
  config.positional_init = "sinusoid";
  EXPECT_NO_THROW(config.Check());
  config.positional_init = "random";
  EXPECT_THROW(config.Check(), std::invalid_argument);
  config.positional_init = "sinusoid";
  config.model_dim = 98;
  config.num_heads = 2;
  EXPECT_THROW(config.Check(), std::invalid_argument);  // a sine and a cosine per frequency and axis
}

TEST(RotationNetwork, IdentityAttentionInitMakesLogitsTheTokensDotProducts) {
  RotationNetworkConfig config = testing::SmallCompactConfig();
  config.attention_init = "identity";
  RotationNetwork network(config);
  const int d = config.model_dim;
  auto* cross = network->decoder0->layers[0]->as<torch::nn::TransformerDecoderLayerImpl>()->multihead_attn.get();
  const torch::Tensor identity = torch::eye(d);
  EXPECT_TRUE(torch::equal(cross->in_proj_weight.slice(0, 0, d), identity));
  EXPECT_TRUE(torch::equal(cross->in_proj_weight.slice(0, d, 2 * d), identity));
  EXPECT_FALSE(torch::equal(cross->in_proj_weight.slice(0, 2 * d, 3 * d), identity));  // values as default
  auto* encoder_attention = network->encoder->layers[1]->as<CrossImageEncoderLayer>()->attention.get();
  EXPECT_TRUE(torch::equal(encoder_attention->in_proj_weight.slice(0, d, 2 * d), identity));
  // The default leaves LibTorch's initialization.
  RotationNetwork plain(testing::SmallCompactConfig());
  EXPECT_FALSE(torch::equal(
      plain->decoder0->layers[0]->as<torch::nn::TransformerDecoderLayerImpl>()->multihead_attn->in_proj_weight.slice(
          0, 0, d),
      identity));
  config.attention_init = "eye";
  EXPECT_THROW(config.Check(), std::invalid_argument);
}

TEST(RotationNetwork, MatchDisplacementIsWhereTheAttentionLandsMinusWhereTheTokenIs) {
  const int side = 4, n = side * side;
  const torch::Tensor centres = TokenCentres(side, torch::kFloat32);
  EXPECT_TRUE(torch::allclose(centres[side + 2], torch::tensor({0.25f, -0.25f})));  // row 1, column 2
  // Head 0 of token 5 looks at token 7 only; head 1 halves its attention between tokens 0 and 15.
  torch::Tensor weights = torch::full({1, 2, n, n}, 1.0 / n);
  weights[0][0][5].zero_();
  weights[0][0][5][7] = 1.0;
  weights[0][1][5].zero_();
  weights[0][1][5][0] = 0.5;
  weights[0][1][5][15] = 0.5;
  const torch::Tensor features = MatchDisplacement(weights, side);  // (N, B, H * 3)
  ASSERT_EQ(features.sizes(), torch::IntArrayRef({n, 1, 6}));
  const torch::Tensor at5 = features[5][0];
  EXPECT_NEAR(at5[0].item<double>(), 1.0, 1e-6);   // token 7 is two columns right: +2 * 0.5
  EXPECT_NEAR(at5[1].item<double>(), 0.0, 1e-6);   // same row
  EXPECT_NEAR(at5[2].item<double>(), 0.0, 1e-6);   // no spread
  EXPECT_NEAR(at5[3].item<double>(), 0.25, 1e-6);  // mean of tokens 0 and 15 is the centre; token 5 is at -0.25
  EXPECT_NEAR(at5[4].item<double>(), 0.25, 1e-6);
  EXPECT_NEAR(at5[5].item<double>(), 2 * 0.75 * 0.75, 1e-6);  // both at (+-0.75, +-0.75) from the mean
}

TEST(RotationNetwork, MatchDisplacementLeavesDecoderZeroAsLibTorchComputesIt) {
  torch::manual_seed(2);
  RotationNetworkConfig config = testing::SmallCompactConfig();
  config.match_displacement = true;
  RotationNetwork network(config);
  network->eval();
  torch::NoGradGuard no_grad;
  network->match_embedding->weight.zero_();
  network->match_embedding->bias.zero_();
  const torch::Tensor tokens1 = torch::randn({16, 3, config.model_dim}),
                      tokens2 = torch::randn({16, 3, config.model_dim});
  EXPECT_LT((network->Decode0(tokens1, tokens2) - network->decoder0(tokens1, tokens2)).abs().max().item<double>(),
            1e-5);
  // And the embedded displacement is added: with it, the output changes.
  network->match_embedding->bias.fill_(1.0);
  EXPECT_GT((network->Decode0(tokens1, tokens2) - network->decoder0(tokens1, tokens2)).abs().max().item<double>(), 0.5);
  EXPECT_EQ(network(torch::randn({2, 3, 64, 64}), torch::randn({2, 3, 64, 64})).sizes(), torch::IntArrayRef({2, 4}));
}

TEST(RotationNetwork, DecoderForwardIsLibTorchsDecoder) {
  torch::manual_seed(3);
  RotationNetwork network(testing::SmallCompactConfig());
  network->eval();
  torch::NoGradGuard no_grad;
  const int64_t d = network->config.model_dim;
  const torch::Tensor tokens = torch::randn({16, 3, d}), memory = torch::randn({9, 3, d});
  const torch::Tensor ours = DecoderForward(*network->decoder1, tokens, memory);
  EXPECT_LT((ours - network->decoder1(tokens, memory)).abs().max().item<double>(), 1e-6);
  auto* layer = network->decoder0->layers[0]->as<torch::nn::TransformerDecoderLayerImpl>();
  const auto [decoded, weights] = DecoderLayerWithCrossAttention(*layer, tokens, memory);
  EXPECT_LT((decoded - layer->forward(tokens, memory)).abs().max().item<double>(), 1e-6);
  EXPECT_EQ(weights.sizes(), torch::IntArrayRef({3, network->config.num_heads, 16, 9}));
}

// bf16 inference keeps the LayerNorms in fp32 (transformer_layers.h) and the rest of the pair stages in bf16.
TEST(RotationNetwork, Bf16PairStagesRunTheirLayerNormsInFp32) {
  torch::manual_seed(4);
  RotationNetwork network(testing::SmallCompactConfig());
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor images1 = torch::randn({3, 3, 64, 64}), images2 = torch::randn({3, 3, 64, 64});
  const torch::Tensor tokens1 = network->Embed(images1), tokens2 = network->Embed(images2);
  const torch::Tensor fp32 = network->PairHead(tokens1, tokens2);
  network->CastPairStagesTo(torch::kBFloat16);
  int layer_norms = 0;
  for (const auto& module : network->modules()) {
    if (auto* norm = module->as<torch::nn::LayerNormImpl>()) {
      ++layer_norms;
      EXPECT_EQ(norm->weight.scalar_type(), torch::kFloat32);
    }
  }
  EXPECT_GT(layer_norms, 0);
  EXPECT_EQ(network->decoder1->layers[0]->as<torch::nn::TransformerDecoderLayerImpl>()->linear1->weight.scalar_type(),
            torch::kBFloat16);
  const torch::Tensor bf16 = network->PairHead(tokens1, tokens2);
  EXPECT_EQ(bf16.scalar_type(), torch::kFloat32);
  for (int64_t k = 0; k < 3; ++k) {
    const QuaternionWxyz q_fp32 = QuaternionOfRow(fp32, k).normalized(), q_bf16 = QuaternionOfRow(bf16, k).normalized();
    EXPECT_LT(GeodesicErrorDeg(q_fp32, q_bf16), 3.0) << "pair " << k;
  }
}

TEST(RotationNetwork, CrossAttentionEncoderEqualsTheMaskedForm) {
  torch::manual_seed(1);
  CrossImageEncoder encoder(2, 32, 4, 64, 0.1);
  encoder->eval();  // dropout off
  const int n = 50;
  const torch::Tensor tokens1 = torch::randn({n, 3, 32}), tokens2 = torch::randn({n, 3, 32});
  const auto [out1, out2] = encoder(tokens1, tokens2);
  const torch::Tensor masked = encoder->ForwardMasked(torch::cat({tokens1, tokens2}, 0), n);
  EXPECT_LT((torch::cat({out1, out2}, 0) - masked).abs().max().item<double>(), 1e-5);
  // Without the mask the result differs: the mask is what makes the two forms one.
  const torch::Tensor unmasked = encoder->layers[0]->as<CrossImageEncoderLayer>()->ForwardMasked(
      torch::cat({tokens1, tokens2}, 0), torch::zeros({2 * n, 2 * n}));
  const auto [first1, first2] = encoder->layers[0]->as<CrossImageEncoderLayer>()->forward(tokens1, tokens2);
  EXPECT_GT((torch::cat({first1, first2}, 0) - unmasked).abs().max().item<double>(), 1e-3);
}

TEST(RotationNetwork, EncoderMaskZeroesWithinImageAttention) {
  torch::manual_seed(2);
  CrossImageEncoderLayer layer(32, 4, 64, 0.0);
  layer->eval();
  const int n = 6;
  const torch::Tensor tokens = torch::randn({2 * n, 1, 32});
  const auto [attended, weights] = layer->attention->forward(tokens, tokens, tokens, torch::Tensor(),
                                                             /*need_weights=*/true, CrossImageAttentionMask(n));
  ASSERT_EQ(weights.sizes(), torch::IntArrayRef({1, 2 * n, 2 * n}));
  for (int i = 0; i < 2 * n; ++i) {
    for (int j = 0; j < 2 * n; ++j) {
      const bool same_image = (i < n) == (j < n);
      if (same_image) {
        EXPECT_EQ(weights[0][i][j].item<float>(), 0.0f) << i << "," << j;
      } else {
        EXPECT_GT(weights[0][i][j].item<float>(), 0.0f) << i << "," << j;
      }
    }
  }
}

TEST(RotationNetwork, EncoderAttentionWeightsAreTheCrossBlocksOfTheMaskedAttention) {
  torch::manual_seed(4);
  CrossImageEncoder encoder(2, 32, 4, 64, 0.1);
  encoder->eval();
  const int n = 9;
  const torch::Tensor tokens1 = torch::randn({n, 2, 32}), tokens2 = torch::randn({n, 2, 32});
  const auto per_layer = encoder->AttentionWeights(tokens1, tokens2);
  ASSERT_EQ(per_layer.size(), 2u);
  // Layer 0 against the plain masked 2N x 2N attention over the concatenated tokens.
  const torch::Tensor full = std::get<1>(encoder->layers[0]->as<CrossImageEncoderLayer>()->attention->forward(
      torch::cat({tokens1, tokens2}, 0), torch::cat({tokens1, tokens2}, 0), torch::cat({tokens1, tokens2}, 0),
      torch::Tensor(), /*need_weights=*/true, CrossImageAttentionMask(n)));
  const auto& [one_to_two, two_to_one] = per_layer[0];
  ASSERT_EQ(one_to_two.sizes(), torch::IntArrayRef({2, n, n}));
  EXPECT_LT((one_to_two - full.slice(1, 0, n).slice(2, n, 2 * n)).abs().max().item<double>(), 1e-6);
  EXPECT_LT((two_to_one - full.slice(1, n, 2 * n).slice(2, 0, n)).abs().max().item<double>(), 1e-6);
  // Layer 1 sees the first layer's output: rows are distributions, and differ from layer 0's.
  EXPECT_LT((per_layer[1].first.sum(2) - 1.0).abs().max().item<double>(), 1e-5);
  EXPECT_GT((per_layer[1].first - one_to_two).abs().max().item<double>(), 1e-4);
}

TEST(RotationNetwork, ImageIdentityEmbeddingMakesTheOrderOfThePairMatter) {
  torch::manual_seed(3);
  RotationNetwork network(RotationNetworkConfig::Compact());
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::randn({2, 3, 128, 128}), b = torch::randn({2, 3, 128, 128});
  const torch::Tensor c = torch::randn({2, 3, 128, 128});
  // Relative to how much the output changes with the input at all (little, untrained):
  const auto swap_effect = [&] {
    return (network(a, b) - network(b, a)).abs().max().item<double>() /
           (network(a, b) - network(a, c)).abs().max().item<double>();
  };
  EXPECT_GT(swap_effect(), 0.1);
  // Without it the network is exactly symmetric (as the released code is): it could not tell R from R^-1.
  network->image_identity.zero_();
  EXPECT_LT(swap_effect(), 1e-3);
}

TEST(RotationNetwork, StoppedSamplesTrainTheCascadeButNotTheMatching) {
  torch::manual_seed(4);
  RotationNetwork network(RotationNetworkConfig::FromSpec("compact:match_displacement=true"));
  network->train();
  torch::manual_seed(5);  // one dropout draw for both forwards
  const torch::Tensor a = torch::randn({2, 3, 128, 128}), b = torch::randn({2, 3, 128, 128});
  const torch::Tensor stop = torch::tensor({true, false});
  torch::manual_seed(6);
  const torch::Tensor plain = network->ForwardOutput(a, b);
  torch::manual_seed(6);
  const torch::Tensor stopped = network->ForwardOutput(a, b, stop);
  EXPECT_TRUE(torch::equal(plain, stopped));     // the same values; only the gradient differs
  const auto gradient_norms = [&](int sample) {  // backbone, Decoder-0, head: of sample's output alone
    network->zero_grad();
    torch::manual_seed(6);
    network->ForwardOutput(a, b, stop)[sample].sum().backward();
    const auto norm = [](const torch::nn::Module& module) {
      double total = 0;
      for (const auto& p : module.parameters()) total += p.grad().defined() ? p.grad().norm().item<double>() : 0.0;
      return total;
    };
    return std::array<double, 3>{norm(*network->backbone), norm(*network->decoder0), norm(*network->head2)};
  };
  const std::array<double, 3> of_stopped = gradient_norms(0), of_plain = gradient_norms(1);
  EXPECT_EQ(of_stopped[0], 0.0);
  EXPECT_EQ(of_stopped[1], 0.0);
  EXPECT_GT(of_stopped[2], 0.0);
  EXPECT_GT(of_plain[0], 0.0);
  EXPECT_GT(of_plain[1], 0.0);
  EXPECT_GT(of_plain[2], 0.0);
}

TEST(RotationNetwork, PaperPresetPredictsUnitQuaternions) {
  torch::manual_seed(2);
  RotationNetwork network(RotationNetworkConfig::Paper());
  network->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor q = network(torch::randn({2, 3, 128, 128}), torch::randn({2, 3, 128, 128}));
  ASSERT_EQ(q.sizes(), torch::IntArrayRef({2, 4}));
  EXPECT_LT((q.norm(2, 1) - 1.0).abs().max().item<double>(), 1e-5);
  // Negative components are representable (the released code's ReLU on the output made them impossible).
  EXPECT_LT(q.min().item<double>(), 0.0);
}

TEST(RotationNetwork, OneTrainingStepReachesEveryParameter) {
  torch::manual_seed(3);
  RotationNetwork network(RotationNetworkConfig::Compact());
  network->train();
  std::vector<torch::Tensor> before;
  for (const auto& parameter : network->parameters()) before.push_back(parameter.detach().clone());
  torch::optim::Adam optimizer(network->parameters(), torch::optim::AdamOptions(5e-4).betas({0.9, 0.999}).eps(1e-10));
  const torch::Tensor target =
      torch::nn::functional::normalize(torch::randn({3, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor loss =
      SignInvariantQuaternionLoss(network(torch::randn({3, 3, 128, 128}), torch::randn({3, 3, 128, 128})), target);
  optimizer.zero_grad();
  loss.backward();
  optimizer.step();
  const auto named = network->named_parameters();
  size_t k = 0;
  for (const auto& item : named) {
    EXPECT_GT((item.value().detach() - before[k]).abs().max().item<double>(), 0.0) << item.key() << " did not train";
    ++k;
  }
  EXPECT_GT(k, 100u);
  EXPECT_THROW(RotationNetworkConfig::FromPreset("huge"), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
