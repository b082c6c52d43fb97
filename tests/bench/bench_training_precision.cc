// Training and inference speed of the rotation networks in fp32 and bf16 (autocast), NCHW and channels-last,
// on this CPU, with the ratio to fp32 NCHW measured in the same run. Prints a Markdown table.
//   bench_training_precision [THREADS [BATCH [SPEC ...]]]   (default: 1 20 compact compact:head=yaw_pitch_bins
//                                                             compact:upsampling_stages=1 densecorrvol)
// SPEC is a cascaded-attention preset with overrides (model/rotation_network_config.h) or "densecorrvol".
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "model/memory_reuse.h"
#include "model/mixed_precision.h"
#include "model/rotation_training.h"

namespace {

using colmapx::Precision;

template <typename Work>
double MillisecondsPer(int repeats, Work work) {
  work();  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) work();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repeats;
}

std::unique_ptr<colmapx::TrainableNetwork> MakeNetwork(const std::string& spec) {
  torch::manual_seed(0);
  if (spec == "densecorrvol") {
    return std::make_unique<colmapx::DenseCorrVolTrainee>(
        colmapx::DenseCorrVolNetwork(colmapx::DenseCorrVolConfig::Compact()));
  }
  return std::make_unique<colmapx::CascadedAttentionTrainee>(
      colmapx::RotationNetwork(colmapx::RotationNetworkConfig::FromSpec(spec)));
}

struct Timing {
  double train_ms = 0.0, inference_ms = 0.0;
};

Timing Measure(const std::string& spec, Precision precision, bool channels_last, int batch) {
  const std::unique_ptr<colmapx::TrainableNetwork> network = MakeNetwork(spec);
  if (channels_last) colmapx::ToChannelsLast(network->Module());
  const torch::Tensor images1 = colmapx::InMemoryFormat(torch::randn({batch, 3, 128, 128}), channels_last);
  const torch::Tensor images2 = colmapx::InMemoryFormat(torch::randn({batch, 3, 128, 128}), channels_last);
  const torch::Tensor target =
      torch::nn::functional::normalize(torch::randn({batch, 4}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor views = torch::rand({batch, 4}) * 60.0 - 30.0;
  torch::optim::Adam optimizer(network->Module().parameters(), torch::optim::AdamOptions(5e-4).eps(1e-10));
  network->Module().train();
  Timing timing;
  timing.train_ms = MillisecondsPer(3,
                                    [&] {
                                      optimizer.zero_grad();
                                      torch::Tensor loss;
                                      {
                                        const colmapx::AutocastGuard autocast(precision);
                                        loss = network->Loss(images1, images2, target, views);
                                      }
                                      loss.backward();
                                      optimizer.step();
                                    }) /
                    batch;
  network->Module().eval();
  torch::NoGradGuard no_grad;
  timing.inference_ms = MillisecondsPer(3,
                                        [&] {
                                          const colmapx::AutocastGuard autocast(precision);
                                          network->Predict(images1, images2);
                                        }) /
                        batch;
  return timing;
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::stoi(argv[1]) : 1;
  const int batch = argc > 2 ? std::stoi(argv[2]) : 20;
  std::vector<std::string> specs;
  for (int k = 3; k < argc; ++k) specs.push_back(argv[k]);
  if (specs.empty()) {
    specs = {"compact", "compact:head=yaw_pitch_bins", "compact:upsampling_stages=1", "densecorrvol"};
  }
  torch::set_num_threads(threads);
  colmapx::KeepFreedMemoryForReuse();  // as the colmap-extended commands run
  std::printf("threads: %d, batch: %d; ratios against fp32 NCHW of the same network in this run\n\n", threads, batch);
  std::printf("| network | precision | layout | train ms/pair | speed-up | inference ms/pair | speed-up |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|\n");
  for (const std::string& spec : specs) {
    Timing baseline;
    for (const Precision precision : {Precision::kFloat32, Precision::kBFloat16}) {
      for (const bool channels_last : {false, true}) {
        const Timing t = Measure(spec, precision, channels_last, batch);
        if (precision == Precision::kFloat32 && !channels_last) baseline = t;
        std::printf("| %s | %s | %s | %.1f | %.2fx | %.2f | %.2fx |\n", spec.c_str(),
                    colmapx::PrecisionName(precision).c_str(), channels_last ? "channels-last" : "NCHW", t.train_ms,
                    baseline.train_ms / t.train_ms, t.inference_ms, baseline.inference_ms / t.inference_ms);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
