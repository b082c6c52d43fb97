// LibTorch's CPU dropout against model/fast_dropout.h's on the tensors the cascade drops in training
// (attention weights of 8 x 8 and 16 x 16 tokens, a residual stream), forward and backward, with the
// ratio measured in the same run. Prints a Markdown table.
//   bench_dropout [THREADS]   (default 1)
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "model/fast_dropout.h"

namespace {

template <typename Dropout>
double MillisecondsPerStep(const torch::Tensor& values, Dropout dropout) {
  const auto step = [&] {
    const torch::Tensor input = values.detach().requires_grad_(true);
    dropout(input).sum().backward();
  };
  step();  // warm-up
  const int repeats = 5;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) step();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repeats;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::stoi(argv[1]) : 1;
  torch::set_num_threads(threads);
  struct Case {
    std::string name;
    std::vector<int64_t> shape;
  };
  // Batch 20 pairs x 4 heads = 80 attention maps per image and layer.
  const std::vector<Case> cases = {{"attention weights, 8 x 8 tokens (80 x 64 x 64)", {80, 64, 64}},
                                   {"attention weights, 16 x 16 tokens (80 x 256 x 256)", {80, 256, 256}},
                                   {"residual stream, 16 x 16 tokens (256 x 20 x 96)", {256, 20, 96}}};
  std::printf("threads: %d, p = 0.1, forward + backward; ratio = LibTorch / fast\n\n", threads);
  std::printf("| tensor | LibTorch dropout ms | fast dropout ms | speed-up |\n|---|---:|---:|---:|\n");
  for (const Case& c : cases) {
    const torch::Tensor values = torch::rand(c.shape);
    const double libtorch = MillisecondsPerStep(values, [](const torch::Tensor& x) {
      return torch::nn::functional::dropout(x, torch::nn::functional::DropoutFuncOptions().p(0.1).training(true));
    });
    const double fast =
        MillisecondsPerStep(values, [](const torch::Tensor& x) { return colmapx::FastDropout(x, 0.1, true); });
    std::printf("| %s | %.2f | %.2f | %.1fx |\n", c.name.c_str(), libtorch, fast, libtorch / fast);
  }
  return 0;
}
