#include "model/quaternion_loss.h"

#include <random>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"

namespace colmapx {
namespace {

TEST(QuaternionLoss, MatchesTheConventionsDistanceAndIgnoresSign) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  const int batch = 32;
  torch::Tensor predicted = torch::empty({batch, 4}, torch::kFloat64);
  torch::Tensor ground_truth = torch::empty({batch, 4}, torch::kFloat64);
  for (int i = 0; i < batch; ++i) {
    QuaternionWxyz p(normal(rng), normal(rng), normal(rng), normal(rng));
    const QuaternionWxyz g = CanonicalQuaternion(QuaternionWxyz(normal(rng), normal(rng), normal(rng), normal(rng)));
    for (int k = 0; k < 4; ++k) {
      predicted[i][k] = 3.0 * p(k);  // unnormalized on purpose
      ground_truth[i][k] = g(k);
    }
  }
  const torch::Tensor distances = SignInvariantQuaternionDistances(predicted, ground_truth);
  for (int i = 0; i < batch; ++i) {
    QuaternionWxyz p, g;
    for (int k = 0; k < 4; ++k) {
      p(k) = predicted[i][k].item<double>();
      g(k) = ground_truth[i][k].item<double>();
    }
    EXPECT_NEAR(distances[i].item<double>(), SignInvariantQuaternionDistance(p, g), 1e-12);
  }
  EXPECT_NEAR(SignInvariantQuaternionLoss(-ground_truth, ground_truth).item<double>(), 0.0, 1e-12);
  EXPECT_NEAR(SignInvariantQuaternionLoss(5.0 * ground_truth, ground_truth).item<double>(), 0.0, 1e-12);
}

TEST(QuaternionLoss, GradientPullsTowardTheNearerSign) {
  torch::Tensor ground_truth = torch::tensor({{1.0, 0.0, 0.0, 0.0}});
  torch::Tensor predicted = torch::tensor({{-0.9, 0.3, 0.0, 0.0}}, torch::requires_grad());
  SignInvariantQuaternionLoss(predicted, ground_truth).backward();
  // The nearer target is -q_gt = (-1, 0, 0, 0): the x component must shrink.
  EXPECT_GT(predicted.grad()[0][1].item<double>(), 0.0);
  EXPECT_THROW(SignInvariantQuaternionLoss(torch::zeros({2, 3}), torch::zeros({2, 3})), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
