// bfloat16 on the CPU: this CPU's AVX512-BF16 (through oneDNN) runs convolutions and matrix products 3-20x
// faster in bf16 than in fp32, and channels-last tensors let oneDNN's convolutions skip their layout
// reorders. Autocast keeps the weights, the loss and the optimizer state in fp32 (mixed precision).
#pragma once

#include <string>

#include <torch/torch.h>

namespace colmapx {

// "fp32" (everything in float32) or "bf16" (autocast to bfloat16 inside forward passes).
enum class Precision { kFloat32, kBFloat16 };
// Throws std::invalid_argument naming the value when it is neither "fp32" nor "bf16".
Precision PrecisionFromName(const std::string& name);
std::string PrecisionName(Precision precision);

// The precision of a scope, as Python's `with torch.autocast("cpu", dtype=..., enabled=...)`: kBFloat16
// turns CPU autocast to bfloat16 on (convolutions, linear layers and matrix products in bf16, reductions
// and losses in fp32), kFloat32 turns it off (for parts that have no bf16 kernel, whose inputs must then be
// cast to float). The previous state comes back at the end; the last guard out clears autocast's cache of
// cast weights.
class AutocastGuard {
 public:
  explicit AutocastGuard(Precision precision);
  ~AutocastGuard();
  AutocastGuard(const AutocastGuard&) = delete;
  AutocastGuard& operator=(const AutocastGuard&) = delete;

 private:
  bool previous_enabled_ = false;
  at::ScalarType previous_dtype_ = at::kBFloat16;
};

// Every 4-D parameter and buffer of `module` (the convolutions) to channels-last memory format in place.
void ToChannelsLast(torch::nn::Module& module);
// (B, C, H, W) images to channels-last when `channels_last` (a no-op otherwise).
torch::Tensor InMemoryFormat(const torch::Tensor& images, bool channels_last);

}  // namespace colmapx
