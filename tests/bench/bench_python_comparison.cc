// The same network in LibTorch C++ (ours) and in PyTorch-Python eager mode (scripts/rotation_network_eager.py,
// Debian python3-torch), with the same weights on the same inputs, in one run: time per pair of our fp32
// forward, of our bf16 forward (the backbone under autocast with channels-last tensors, the pair stages cast
// to bf16 with fp32 LayerNorms: RotationEstimator's bf16 inference) and of Python's fp32 forward, each with
// glibc's allocator as it comes and with freed memory kept for reuse (model/memory_reuse.h, as our LibTorch
// commands run; Python through GLIBC_TUNABLES). Ours runs LibTorch's AVX512 kernels where the CPU has them
// (model/cpu_kernels.h, as the commands do); Python's second run gets them too. Printed: the speed-up of
// each over Python as it comes and over Python with the same settings, the largest output difference of
// Python's (must be <= 1e-4) and the rotation difference of bf16 from fp32 in degrees, FLOPs per pair
// (PyTorch's profiler), GFLOP/s, and the rate of a 2048^3 bf16 matrix product on this CPU in the same run
// as the reference of what bf16 can reach.
//   bench_python_comparison SCRIPT [THREADS [SPEC [BATCH]]]    (default: 2 paper 2)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/rotation_conventions.h"
#include "model/cpu_kernels.h"
#include "model/memory_reuse.h"
#include "model/mixed_precision.h"
#include "model/quaternion_rows.h"
#include "model/rotation_network.h"
#include "model/rotation_weights.h"

namespace {

namespace fs = std::filesystem;

void WriteFloats(const fs::path& path, const torch::Tensor& tensor) {
  const torch::Tensor t = tensor.to(torch::kFloat32).contiguous();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(t.data_ptr<float>()), t.numel() * sizeof(float));
}

// Milliseconds per call, the mean of `repeats` after one warm-up call (as the Python side times).
double MeanMs(int repeats, const std::function<void()>& call) {
  call();
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) call();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repeats;
}

// Geodesic angles, degrees, between the rows of two (B, 4) quaternion tensors (either sign).
std::vector<double> RowAnglesDeg(const torch::Tensor& a, const torch::Tensor& b) {
  const std::vector<colmapx::QuaternionWxyz> x = colmapx::QuaternionsOfRows(a), y = colmapx::QuaternionsOfRows(b);
  std::vector<double> angles;
  for (size_t k = 0; k < x.size(); ++k)
    angles.push_back(colmapx::GeodesicErrorDeg(x[k].normalized(), y[k].normalized()));
  return angles;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCRIPT [THREADS [SPEC [BATCH]]]\n", argv[0]);
    return 2;
  }
  const std::string script = argv[1];
  const int threads = argc > 2 ? std::stoi(argv[2]) : 2;
  const std::string spec = argc > 3 ? argv[3] : "paper";
  const int batch = argc > 4 ? std::stoi(argv[4]) : 2;
  const int repeats = 3;
  const std::string kernels = colmapx::PreferAvx512Kernels();  // before the first LibTorch operation
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  const fs::path folder = fs::temp_directory_path() / "colmapx_bench_python_comparison";
  fs::remove_all(folder);
  fs::create_directories(folder);
  colmapx::RotationNetwork network(colmapx::RotationNetworkConfig::FromSpec(spec));
  network->eval();
  colmapx::SaveRotationWeights(network, (folder / "weights.pt").string(), {{"training_command", "untrained, seed 0"}});
  const int s = network->config.image_size;
  const torch::Tensor images1 = torch::randn({batch, 3, s, s}), images2 = torch::randn({batch, 3, s, s});
  torch::NoGradGuard no_grad;
  // First with glibc's mmap and trimming (its values set explicitly), then with freed memory kept.
  double cpp_ms[2], bf16_ms[2];
  colmapx::KeepFreedMemoryForReuse(false);
  const torch::Tensor output = network(images1, images2);
  const auto fp32_forward = [&] { network(images1, images2); };
  cpp_ms[0] = MeanMs(repeats, fp32_forward) / batch;
  colmapx::KeepFreedMemoryForReuse(true);
  cpp_ms[1] = MeanMs(repeats, fp32_forward) / batch;

  colmapx::ToChannelsLast(*network);
  network->CastPairStagesTo(torch::kBFloat16);
  const torch::Tensor images1_cl = colmapx::InMemoryFormat(images1, true);
  const torch::Tensor images2_cl = colmapx::InMemoryFormat(images2, true);
  const auto bf16_forward = [&] {
    const colmapx::AutocastGuard bf16(colmapx::Precision::kBFloat16);
    return network(images1_cl, images2_cl).to(torch::kFloat32);
  };
  const torch::Tensor bf16_output = bf16_forward();
  bf16_ms[1] = MeanMs(repeats, [&] { bf16_forward(); }) / batch;
  colmapx::KeepFreedMemoryForReuse(false);
  bf16_ms[0] = MeanMs(repeats, [&] { bf16_forward(); }) / batch;
  colmapx::KeepFreedMemoryForReuse(true);
  std::vector<double> bf16_angles = RowAnglesDeg(output, bf16_output);
  std::sort(bf16_angles.begin(), bf16_angles.end());

  const torch::Tensor a = torch::randn({2048, 2048}).to(torch::kBFloat16),
                      b = torch::randn({2048, 2048}).to(torch::kBFloat16);
  const double gemm_gflops = 2.0 * 2048 * 2048 * 2048 / 1e6 / MeanMs(repeats, [&] { torch::mm(a, b); });

  WriteFloats(folder / "images1.f32", images1);
  WriteFloats(folder / "images2.f32", images2);
  WriteFloats(folder / "cpp_output.f32", output);
  std::ofstream(folder / "cpp.json") << nlohmann::json{{"batch", batch}, {"repeats", repeats}}.dump();
  // Python as it comes, then with what KeepFreedMemoryForReuse sets with mallopt and our kernel choice.
  const std::string same_settings = "env GLIBC_TUNABLES=" + colmapx::FreedMemoryReuseGlibcTunables() +
                                    (kernels.empty() ? std::string() : " ATEN_CPU_CAPABILITY=" + kernels) + " ";
  nlohmann::json python[2];
  for (int kept = 0; kept < 2; ++kept) {
    const std::string command = (kept ? same_settings : std::string("env -u ATEN_CPU_CAPABILITY ")) +
                                "/usr/bin/python3 " + script + " " + folder.string() + " " + std::to_string(threads);
    if (std::system(command.c_str()) != 0) {
      std::fprintf(stderr, "%s failed (is python3-torch installed? scripts/install_deps.sh)\n", command.c_str());
      return 1;
    }
    python[kept] = nlohmann::json::parse(std::ifstream(folder / "python.json"));
  }
  const double python_ms[2] = {python[0]["ms_per_pair"], python[1]["ms_per_pair"]};
  const double flops = python[0]["flops_per_pair"];
  const double difference =
      std::max(python[0]["max_abs_difference"].get<double>(), python[1]["max_abs_difference"].get<double>());
  std::printf("\n%s network, batch %d, %d threads, same weights and inputs (PyTorch %s; our kernels: %s):\n\n",
              spec.c_str(), batch, threads, python[0]["torch_version"].get<std::string>().c_str(),
              kernels.empty() ? "LibTorch's default" : kernels.c_str());
  std::printf(
      "| implementation | freed memory | forward ms/pair | GFLOP/pair | GFLOP/s | speed-up over Python as it comes | "
      "over Python, same settings | output difference |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---|\n");
  const auto row = [&](const char* name, int kept, double ms, const std::string& note) {
    std::printf("| %s | %s | %.1f | %.2f | %.1f | %.2f | %.2f | %s |\n", name,
                kept ? "kept for reuse" : "glibc default", ms, flops / 1e9, flops / 1e6 / ms, python_ms[0] / ms,
                python_ms[kept] / ms, note.c_str());
  };
  char note[160];
  std::snprintf(note, sizeof(note), "max %.1e from ours %s", difference,
                difference <= 1e-4 ? "(<= 1e-4)" : "(EXCEEDS 1e-4)");
  for (int kept = 0; kept < 2; ++kept) row("PyTorch-Python eager, fp32 NCHW", kept, python_ms[kept], note);
  for (int kept = 0; kept < 2; ++kept) row("LibTorch C++ (ours), fp32 NCHW", kept, cpp_ms[kept], "");
  std::snprintf(note, sizeof(note), "rotation vs ours fp32: median %.3f deg, max %.3f deg",
                bf16_angles[bf16_angles.size() / 2], bf16_angles.back());
  for (int kept = 0; kept < 2; ++kept) {
    row("LibTorch C++ (ours), bf16: backbone autocast + channels-last, pair stages bf16", kept, bf16_ms[kept], note);
  }
  std::printf(
      "\nbf16 2048^3 matrix product on this CPU, same run: %.0f GFLOP/s; the bf16 network as our commands run it "
      "reaches %.0f%% of it (%.2fx from it).\n",
      gemm_gflops, 100.0 * flops / 1e6 / bf16_ms[1] / gemm_gflops, gemm_gflops / (flops / 1e6 / bf16_ms[1]));
  fs::remove_all(folder);
  return difference <= 1e-4 ? 0 : 1;
}
