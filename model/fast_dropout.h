// Dropout whose keep mask is drawn in parallel from a counter-based hash. LibTorch 1.13's CPU dropout
// draws its Bernoulli mask one number at a time on one thread; in the 16 x 16-token cascade that was about
// half of a training step (docs/training.md, "Throughput").
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace colmapx {

// The mask for `shape`: each entry 0 with probability p (to 1 / 65536), else 1 / (1 - p) for that
// quantized p, so that its mean is 1. Entry i depends only on `seed` and i, not on the thread count.
// Throws std::invalid_argument for p outside [0, 1).
torch::Tensor DropoutMask(torch::IntArrayRef shape, double p, uint64_t seed);

// input * DropoutMask(...) while training on the CPU (the seed drawn from LibTorch's default generator, so
// that torch::manual_seed makes it reproducible), LibTorch's dropout on other devices, else input itself.
torch::Tensor FastDropout(const torch::Tensor& input, double p, bool training);

// `dropout`'s probability and training mode, the mask drawn here.
torch::Tensor FastDropout(const torch::nn::DropoutImpl& dropout, const torch::Tensor& input);

}  // namespace colmapx
