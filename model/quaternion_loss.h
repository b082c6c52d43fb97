// Training loss of the rotation estimator: the L2 distance between the ground-truth unit quaternion and
// the normalized prediction, taking the nearer of +q and -q (both are the same rotation).
#pragma once

#include <torch/torch.h>

namespace colmapx {

// predicted: (B, 4) raw network outputs (w, x, y, z); ground_truth: (B, 4) unit quaternions.
// Per sample min(|q_gt - p|, |q_gt + p|) with p = predicted / |predicted|; returns (B).
torch::Tensor SignInvariantQuaternionDistances(const torch::Tensor& predicted, const torch::Tensor& ground_truth);

// Mean over the batch of SignInvariantQuaternionDistances.
torch::Tensor SignInvariantQuaternionLoss(const torch::Tensor& predicted, const torch::Tensor& ground_truth);

}  // namespace colmapx
