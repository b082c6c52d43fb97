// The same network in LibTorch C++ (ours) and in PyTorch-Python eager mode (scripts/rotation_network_eager.py,
// Debian python3-torch), with the same weights on the same inputs, in one run: time per pair, the ratio,
// the largest output difference (must be <= 1e-4), FLOPs per pair (PyTorch's profiler) and GFLOP/s.
//   bench_python_comparison SCRIPT [THREADS [SPEC [BATCH]]]    (default: 2 paper 2)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "model/rotation_network.h"
#include "model/rotation_weights.h"

namespace {

namespace fs = std::filesystem;

void WriteFloats(const fs::path& path, const torch::Tensor& tensor) {
  const torch::Tensor t = tensor.to(torch::kFloat32).contiguous();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(t.data_ptr<float>()), t.numel() * sizeof(float));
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
  const torch::Tensor output = network(images1, images2);
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k) network(images1, images2);
  const double cpp_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / repeats / batch;
  WriteFloats(folder / "images1.f32", images1);
  WriteFloats(folder / "images2.f32", images2);
  WriteFloats(folder / "cpp_output.f32", output);
  std::ofstream(folder / "cpp.json") << nlohmann::json{{"batch", batch}, {"repeats", repeats}}.dump();
  const std::string command = "/usr/bin/python3 " + script + " " + folder.string() + " " + std::to_string(threads);
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "%s failed (is python3-torch installed? scripts/install_deps.sh)\n", command.c_str());
    return 1;
  }
  std::ifstream stream(folder / "python.json");
  const nlohmann::json python = nlohmann::json::parse(stream);
  const double python_ms = python["ms_per_pair"], flops = python["flops_per_pair"],
               difference = python["max_abs_difference"];
  std::printf("\n%s network, batch %d, %d threads, same weights and inputs (PyTorch %s):\n\n", spec.c_str(), batch,
              threads, python["torch_version"].get<std::string>().c_str());
  std::printf(
      "| implementation | forward ms/pair | GFLOP/pair | GFLOP/s | ratio to LibTorch | max output difference |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  std::printf("| LibTorch C++ (ours) | %.1f | %.2f | %.1f | 1.00 | |\n", cpp_ms, flops / 1e9, flops / 1e6 / cpp_ms);
  std::printf("| PyTorch-Python eager | %.1f | %.2f | %.1f | %.2f | %.1e %s |\n", python_ms, flops / 1e9,
              flops / 1e6 / python_ms, python_ms / cpp_ms, difference,
              difference <= 1e-4 ? "(<= 1e-4)" : "(EXCEEDS 1e-4)");
  fs::remove_all(folder);
  return difference <= 1e-4 ? 0 : 1;
}
