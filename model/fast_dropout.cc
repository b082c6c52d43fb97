#include "model/fast_dropout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <ATen/Parallel.h>

namespace colmapx {
namespace {

constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// SplitMix64's output function: a bijective mix of a 64-bit counter.
uint64_t SplitMix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

torch::Tensor DropoutMask(torch::IntArrayRef shape, double p, uint64_t seed) {
  if (!(p >= 0.0 && p < 1.0))
    throw std::invalid_argument("dropout probability must be in [0, 1), not " + std::to_string(p));
  torch::Tensor mask = torch::empty(shape, torch::kFloat32);
  const int64_t count = mask.numel();
  float* values = mask.data_ptr<float>();
  const uint32_t drop_below = static_cast<uint32_t>(std::lround(p * 65536.0));
  const float kept = static_cast<float>(65536.0 / (65536.0 - drop_below));
  const int64_t blocks = (count + 3) / 4;  // one 64-bit draw gives four 16-bit lanes
  at::parallel_for(0, blocks, 1 << 14, [&](int64_t begin, int64_t end) {
    for (int64_t block = begin; block < end; ++block) {
      uint64_t bits = SplitMix64(seed + static_cast<uint64_t>(block + 1) * kGoldenGamma);
      const int64_t first = 4 * block, last = std::min<int64_t>(first + 4, count);
      for (int64_t i = first; i < last; ++i, bits >>= 16) values[i] = (bits & 0xFFFF) < drop_below ? 0.0f : kept;
    }
  });
  return mask;
}

torch::Tensor FastDropout(const torch::Tensor& input, double p, bool training) {
  if (!training || p == 0.0) return input;
  if (!input.device().is_cpu()) return torch::dropout(input, p, training);  // the GPU's own kernel is fused
  const int64_t seed = torch::randint(std::numeric_limits<int64_t>::max(), {1}, torch::kInt64).item<int64_t>();
  const torch::Tensor mask = DropoutMask(input.sizes(), p, static_cast<uint64_t>(seed));
  return input * mask.to(input.scalar_type());
}

torch::Tensor FastDropout(const torch::nn::DropoutImpl& dropout, const torch::Tensor& input) {
  return FastDropout(input, dropout.options.p(), dropout.is_training());
}

}  // namespace colmapx
