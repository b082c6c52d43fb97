#include "model/multihead_attention.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace colmapx {
namespace {

torch::nn::MultiheadAttention Attention(double dropout) {
  torch::manual_seed(11);
  torch::nn::MultiheadAttention attention(torch::nn::MultiheadAttentionOptions(32, 4).dropout(dropout));
  torch::NoGradGuard no_grad;
  attention->in_proj_bias.uniform_(-0.5, 0.5);  // LibTorch starts the biases at 0
  return attention;
}

TEST(MultiheadAttention, EvalForwardIsLibTorchsBitForBit) {
  torch::nn::MultiheadAttention attention = Attention(0.1);
  attention->eval();
  const torch::Tensor x = torch::randn({7, 3, 32}), memory = torch::randn({5, 3, 32});
  const torch::Tensor mask = torch::randn({7, 7});
  // Self-attention with a mask, weights averaged over heads.
  const auto [self_out, self_weights] = attention->forward(x, x, x, {}, true, mask);
  const auto [own_self_out, own_self_weights] =
      MultiheadAttentionForward(*attention, x, x, AttentionWeights::kAveragedOverHeads, mask);
  EXPECT_TRUE(torch::equal(self_out, own_self_out));
  EXPECT_TRUE(torch::equal(self_weights, own_self_weights));
  // Cross-attention, weights per head.
  const auto [cross_out, cross_weights] = attention->forward(x, memory, memory, {}, true, {}, false);
  const auto [own_cross_out, own_cross_weights] =
      MultiheadAttentionForward(*attention, x, memory, AttentionWeights::kPerHead);
  EXPECT_TRUE(torch::equal(cross_out, own_cross_out));
  ASSERT_EQ(own_cross_weights.sizes(), torch::IntArrayRef({3, 4, 7, 5}));
  EXPECT_TRUE(torch::equal(cross_weights, own_cross_weights));
  EXPECT_FALSE(MultiheadAttentionForward(*attention, x, memory).second.defined());
}

TEST(MultiheadAttention, TrainingWithoutDropoutHasLibTorchsGradients) {
  torch::nn::MultiheadAttention attention = Attention(0.0);
  const torch::Tensor x = torch::randn({6, 2, 32}), memory = torch::randn({9, 2, 32});
  std::get<0>(attention->forward(x, memory, memory)).pow(2).sum().backward();
  const torch::Tensor libtorch_grad = attention->in_proj_weight.grad().clone();
  attention->zero_grad();
  MultiheadAttentionForward(*attention, x, memory).first.pow(2).sum().backward();
  EXPECT_LT((attention->in_proj_weight.grad() - libtorch_grad).abs().max().item<double>(), 1e-5);
}

TEST(MultiheadAttention, TrainingDropsAttentionWeightsAndRescalesTheRest) {
  torch::nn::MultiheadAttention attention = Attention(0.2);
  const torch::Tensor x = torch::randn({40, 2, 32});
  attention->eval();
  const torch::Tensor eval_weights = MultiheadAttentionForward(*attention, x, x, AttentionWeights::kPerHead).second;
  attention->train();
  torch::manual_seed(1);
  const torch::Tensor weights = MultiheadAttentionForward(*attention, x, x, AttentionWeights::kPerHead).second;
  const torch::Tensor dropped = weights == 0;
  EXPECT_NEAR(dropped.to(torch::kFloat64).mean().item<double>(), 0.2, 0.02);
  EXPECT_LT((weights - eval_weights / 0.8).masked_select(~dropped).abs().max().item<double>(), 1e-5);
}

}  // namespace
}  // namespace colmapx
