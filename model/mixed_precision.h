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

// CPU autocast to bfloat16 for the lifetime of the guard when `precision` is kBFloat16 (a no-op for fp32):
// convolutions, linear layers and matrix products run in bf16, reductions and losses in fp32. Nested guards
// are fine; the last one out clears autocast's cache of cast weights, as Python's torch.autocast does.
class AutocastGuard {
 public:
  explicit AutocastGuard(Precision precision);
  ~AutocastGuard();
  AutocastGuard(const AutocastGuard&) = delete;
  AutocastGuard& operator=(const AutocastGuard&) = delete;

 private:
  bool enabled_ = false;
  bool previous_enabled_ = false;
  at::ScalarType previous_dtype_ = at::kBFloat16;
};

// Every 4-D parameter and buffer of `module` (the convolutions) to channels-last memory format in place.
void ToChannelsLast(torch::nn::Module& module);
// (B, C, H, W) images to channels-last when `channels_last` (a no-op otherwise).
torch::Tensor InMemoryFormat(const torch::Tensor& images, bool channels_last);

}  // namespace colmapx
