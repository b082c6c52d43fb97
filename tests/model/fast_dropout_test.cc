#include "model/fast_dropout.h"

#include <stdexcept>

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace colmapx {
namespace {

TEST(FastDropout, DropsTheAskedShareAndKeepsTheMean) {
  const torch::Tensor mask = DropoutMask({1000, 1000}, 0.1, 7);
  const double dropped = (mask == 0).to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(dropped, 0.1, 0.002);  // 1e6 draws: the standard error is 0.0003
  const torch::Tensor kept = mask.masked_select(mask != 0);
  EXPECT_EQ(kept.min().item<float>(), kept.max().item<float>());
  EXPECT_NEAR(kept.min().item<float>(), 1.0 / 0.9, 1e-4);
  EXPECT_NEAR(mask.to(torch::kFloat64).mean().item<double>(), 1.0, 0.003);
  // Neighbouring entries (lanes of one draw, and consecutive draws) are not correlated.
  const torch::Tensor flat = (mask.flatten() == 0).to(torch::kFloat64);
  for (int lag : {1, 4, 5}) {
    const double both = (flat.slice(0, 0, -lag) * flat.slice(0, lag)).mean().item<double>();
    EXPECT_NEAR(both, dropped * dropped, 0.002) << "lag " << lag;
  }
}

TEST(FastDropout, MaskDependsOnTheSeedOnlyNotOnTheThreads) {
  const int threads = torch::get_num_threads();
  torch::set_num_threads(1);
  const torch::Tensor one_thread = DropoutMask({300, 700}, 0.25, 42);
  torch::set_num_threads(2);
  const torch::Tensor two_threads = DropoutMask({300, 700}, 0.25, 42);
  torch::set_num_threads(threads);
  EXPECT_TRUE(torch::equal(one_thread, two_threads));
  EXPECT_FALSE(torch::equal(one_thread, DropoutMask({300, 700}, 0.25, 43)));
  EXPECT_NEAR((one_thread == 0).to(torch::kFloat64).mean().item<double>(), 0.25, 0.01);
}

TEST(FastDropout, TrainingMultipliesByAReproducibleMaskAndEvalPassesThrough) {
  const torch::Tensor input = torch::rand({64, 33}) + 0.5;
  EXPECT_TRUE(FastDropout(input, 0.1, /*training=*/false).is_same(input));
  EXPECT_TRUE(FastDropout(input, 0.0, /*training=*/true).is_same(input));
  torch::manual_seed(3);
  const torch::Tensor first = FastDropout(input, 0.1, true);
  torch::manual_seed(3);
  EXPECT_TRUE(torch::equal(first, FastDropout(input, 0.1, true)));
  EXPECT_FALSE(torch::equal(first, FastDropout(input, 0.1, true)));  // the generator moved on
  const torch::Tensor ratio = first / input;
  EXPECT_TRUE(((ratio == 0) | ((ratio - 1.0 / 0.9).abs() < 1e-5)).all().item<bool>());
}

TEST(FastDropout, GradientIsTheMask) {
  const torch::Tensor input = torch::randn({50, 40}).requires_grad_(true);
  torch::manual_seed(5);
  const torch::Tensor output = FastDropout(input, 0.3, true);
  output.sum().backward();
  const torch::Tensor dropped = output == 0;
  EXPECT_TRUE((input.grad().masked_select(dropped) == 0).all().item<bool>());
  EXPECT_TRUE(((input.grad().masked_select(~dropped) - 1.0 / 0.7).abs() < 1e-3).all().item<bool>());
}

TEST(FastDropout, ProbabilityOutsideZeroToOneIsRefused) {
  EXPECT_THROW(DropoutMask({4}, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(DropoutMask({4}, -0.1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
