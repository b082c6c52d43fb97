#include "model/quaternion_loss.h"

#include <stdexcept>

namespace colmapx {

torch::Tensor SignInvariantQuaternionDistances(const torch::Tensor& predicted, const torch::Tensor& ground_truth) {
  if (predicted.dim() != 2 || predicted.size(1) != 4 || !predicted.sizes().equals(ground_truth.sizes())) {
    throw std::invalid_argument("quaternion loss expects two (B, 4) tensors");
  }
  // The epsilon keeps the gradient finite for an all-zero prediction.
  const torch::Tensor unit = predicted / predicted.norm(2, 1, true).clamp_min(1e-12);
  const torch::Tensor minus = (ground_truth - unit).norm(2, 1);
  const torch::Tensor plus = (ground_truth + unit).norm(2, 1);
  return torch::minimum(minus, plus);
}

torch::Tensor SignInvariantQuaternionLoss(const torch::Tensor& predicted, const torch::Tensor& ground_truth) {
  return SignInvariantQuaternionDistances(predicted, ground_truth).mean();
}

}  // namespace colmapx
