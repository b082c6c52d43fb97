// Benchmark of the rotation network on this machine's CPU: parameters, one Adam training step per pair
// (batch 20), and inference per pair with each image embedded once (the SfM use) against the full
// forward pass and against the masked-encoder form, in the same run. Prints a Markdown table.
//   bench_rotation_network [THREADS [BATCH [SPEC ...]]]     (default: 2 20 compact)
// SPEC is a preset, optionally with field overrides: compact:upsampling_stages=0,model_dim=96
// The paper preset at batch 20 needs more memory than a 24 GB CPU machine has (Decoder-1 self-attends
// over 2N = 2048 tokens): measure it with a small batch here, train it on a GPU.
// The last table: a training step of each network with glibc's allocator defaults against freed memory
// kept for reuse (model/memory_reuse.h), in the same run, with the page faults per step.
#include <chrono>
#include <cstdio>
#include <string>

#include "model/dense_correlation_network.h"
#include "model/memory_reuse.h"
#include "model/quaternion_loss.h"
#include "model/rotation_network.h"

namespace {

template <typename Work>
double MillisecondsPer(int repeats, Work work) {
  work();  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) work();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repeats;
}

constexpr int kImages = 30;

struct AllPairsRow {
  std::string preset;
  double cached = 0.0, uncached = 0.0;
};

// Every pair of kImages images, as rotation_prior_estimator runs them: each image embedded once (cache on)
// or once per pair it is in (off); the pair head in batches of 32 either way.
double AllPairsSeconds(colmapx::RotationNetwork& network, int size, bool cache) {
  torch::NoGradGuard no_grad;
  const torch::Tensor images = torch::randn({kImages, 3, size, size});
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < kImages; ++i)
    for (int j = i + 1; j < kImages; ++j) pairs.emplace_back(i, j);
  const auto start = std::chrono::steady_clock::now();
  const torch::Tensor embedded = cache ? network->Embed(images) : torch::Tensor();  // (N, kImages, D)
  for (size_t begin = 0; begin < pairs.size(); begin += 32) {
    const size_t end = std::min(pairs.size(), begin + 32);
    std::vector<int64_t> first, second;
    for (size_t k = begin; k < end; ++k) {
      first.push_back(pairs[k].first);
      second.push_back(pairs[k].second);
    }
    const torch::Tensor i1 = torch::tensor(first), i2 = torch::tensor(second);
    if (cache) {
      network->PairHead(embedded.index_select(1, i1), embedded.index_select(1, i2));
    } else {
      network->PairHead(network->Embed(images.index_select(0, i1)), network->Embed(images.index_select(0, i2)));
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct MemoryReuseRow {
  std::string network;
  double default_ms = 0.0, kept_ms = 0.0;
  double default_faults = 0.0, kept_faults = 0.0;
};

// ms per pair and page faults per step of `step`, with glibc's defaults and then with freed memory kept.
template <typename Step>
MemoryReuseRow CompareMemoryReuse(const std::string& network, int batch, Step step) {
  MemoryReuseRow row{network};
  for (const bool keep : {false, true}) {
    colmapx::KeepFreedMemoryForReuse(keep);
    constexpr int kSteps = 3;
    step();  // two warm-up rounds: a kept heap reaches its peak in two (tests/memory_reuse_test.cc)
    step();
    const long faults = colmapx::MinorPageFaults();
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kSteps; ++k) step();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kSteps / batch;
    const double faults_per_step = static_cast<double>(colmapx::MinorPageFaults() - faults) / kSteps;
    (keep ? row.kept_ms : row.default_ms) = ms;
    (keep ? row.kept_faults : row.default_faults) = faults_per_step;
  }
  return row;  // freed memory kept, as before
}

}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::stoi(argv[1]) : 2;
  const int batch = argc > 2 ? std::stoi(argv[2]) : 20;
  std::vector<std::string> presets;
  for (int k = 3; k < argc; ++k) presets.push_back(argv[k]);
  if (presets.empty()) presets = {"compact"};
  torch::set_num_threads(threads);
  colmapx::KeepFreedMemoryForReuse();  // as the colmap-extended commands run; the last table compares
  std::printf("threads: %d, training batch: %d\n\n", threads, batch);
  std::printf(
      "| preset  | params M | train ms/pair | of which embedding | full forward ms/pair | pair head ms/pair (embedded) "
      "| masked encoder ms/pair |\n");
  std::printf(
      "|---------|---------:|--------------:|-------------------:|---------------------:|-----------------------------:"
      "|-----------------------:|\n");
  std::vector<AllPairsRow> rows;
  std::vector<MemoryReuseRow> memory_rows;
  for (const std::string& preset : presets) {
    torch::manual_seed(0);
    const colmapx::RotationNetworkConfig config = colmapx::RotationNetworkConfig::FromSpec(preset);
    colmapx::RotationNetwork network(config);
    int64_t parameters = 0;
    for (const auto& p : network->parameters()) parameters += p.numel();
    const int s = config.image_size;
    const torch::Tensor images1 = torch::randn({batch, 3, s, s}), images2 = torch::randn({batch, 3, s, s});
    const torch::Tensor target = torch::nn::functional::normalize(torch::randn({batch, 4}),
                                                                  torch::nn::functional::NormalizeFuncOptions().dim(1));
    torch::optim::Adam optimizer(network->parameters(), torch::optim::AdamOptions(5e-4).eps(1e-10));
    network->train();
    const auto train_step = [&] {
      optimizer.zero_grad();
      colmapx::SignInvariantQuaternionLoss(network(images1, images2), target).backward();
      optimizer.step();
    };
    const double train = MillisecondsPer(2, train_step) / batch;
    memory_rows.push_back(CompareMemoryReuse("cascaded " + preset, batch, train_step));
    // The backbone's share of a training step: forward and backward of both images' embeddings only.
    const double train_embedding =
        MillisecondsPer(2,
                        [&] {
                          optimizer.zero_grad();
                          (network->Embed(images1).mean() + network->Embed(images2).mean()).backward();
                        }) /
        batch;
    network->eval();
    torch::NoGradGuard no_grad;
    const torch::Tensor one1 = images1.slice(0, 0, 1), one2 = images2.slice(0, 0, 1);
    const double forward = MillisecondsPer(10, [&] { network(one1, one2); });
    const torch::Tensor tokens1 = network->Embed(one1), tokens2 = network->Embed(one2);
    const double head = MillisecondsPer(10, [&] { network->PairHead(tokens1, tokens2); });
    const double masked = MillisecondsPer(10, [&] { network->PairHead(tokens1, tokens2, /*masked_encoder=*/true); });
    std::printf("| %-7s | %8.2f | %13.1f | %18.1f | %20.1f | %28.1f | %22.1f |\n", preset.c_str(), parameters / 1e6,
                train, train_embedding, forward, head, masked);
    rows.push_back({preset, AllPairsSeconds(network, s, /*cache=*/true), AllPairsSeconds(network, s, false)});
    std::fflush(stdout);
  }
  std::printf("\nAll %d pairs of %d images (batches of 32 pairs):\n\n", kImages * (kImages - 1) / 2, kImages);
  std::printf("| preset | embedding cache on, s | off, s | speed-up |\n|---|---:|---:|---:|\n");
  for (const AllPairsRow& row : rows) {
    std::printf("| %s | %.2f | %.2f | %.1fx |\n", row.preset.c_str(), row.cached, row.uncached,
                row.uncached / row.cached);
  }

  {  // DenseCorrVol compact: the same data path, its own loss
    torch::manual_seed(0);
    colmapx::DenseCorrVolNetwork network(colmapx::DenseCorrVolConfig::Compact());
    const int s = network->config.backbone.image_size;
    const torch::Tensor images1 = torch::randn({batch, 3, s, s}), images2 = torch::randn({batch, 3, s, s});
    const torch::Tensor views = torch::rand({batch, 4}) * 60.0 - 30.0;
    torch::optim::Adam optimizer(network->parameters(), torch::optim::AdamOptions(5e-4).eps(1e-10));
    network->train();
    memory_rows.push_back(CompareMemoryReuse("DenseCorrVol compact", batch, [&] {
      optimizer.zero_grad();
      colmapx::YawPitchBinsLoss(network(images1, images2), views).backward();
      optimizer.step();
    }));
  }
  std::printf("\nTraining step, glibc's allocator defaults against freed memory kept for reuse (batch %d):\n\n", batch);
  std::printf("| network | default ms/pair | kept ms/pair | speed-up | page faults per step: default | kept |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (const MemoryReuseRow& row : memory_rows) {
    std::printf("| %s | %.1f | %.1f | %.2fx | %.0f | %.0f |\n", row.network.c_str(), row.default_ms, row.kept_ms,
                row.default_ms / row.kept_ms, row.default_faults, row.kept_faults);
  }
  return 0;
}
