// Benchmark: robust rotation averaging against the plain chordal L2 solution, in one run, on synthetic
// graphs with about 20 edges per camera, 1 deg noise and 5% outliers. Prints a Markdown table with the wall
// time, its ratio to chordal L2's on the same graph, the peak resident memory of each solve (the graph
// included) and the errors after aligning the gauge.
//   bench_rotation_averaging [NUM_CAMERAS[:EDGES_PER_CAMERA] ...]     (default: 1000 10000)
#include <chrono>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <string>

#include "priors/rotation_averaging.h"
#include "tests/support/synthetic_view_graph.h"

namespace {

using colmapx::testing::AlignedErrorsDeg;

// Linux resets the peak resident set size (VmHWM) when 5 is written to clear_refs.
void ResetPeakMemory() { std::ofstream("/proc/self/clear_refs") << "5"; }

double PeakMemoryMb() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0.0;
}

template <typename Solve>
void Row(const char* method, int cameras, size_t edges, Solve solve,
         const std::unordered_map<colmapx::ImageId, Eigen::Matrix3d>& truth, double baseline_seconds,
         double* seconds_out) {
  ResetPeakMemory();
  const auto start = std::chrono::steady_clock::now();
  const auto rotations = solve();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double peak_mb = PeakMemoryMb();
  const std::vector<double> errors = AlignedErrorsDeg(rotations, truth);
  const double mean = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
  std::printf("| %7d | %8zu | %-22s | %8.2f | %7.2fx | %8.0f | %8.3f | %8.3f | %8.3f |\n", cameras, edges, method,
              seconds, baseline_seconds > 0 ? seconds / baseline_seconds : 1.0, peak_mb, errors[errors.size() / 2],
              mean, errors.back());
  std::fflush(stdout);
  if (seconds_out) *seconds_out = seconds;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::pair<int, int>> sizes;  // cameras, edges per camera
  for (int i = 1; i < argc; ++i) {
    const std::string size = argv[i];
    const size_t colon = size.find(':');
    sizes.emplace_back(std::stoi(size.substr(0, colon)), colon == std::string::npos ? 20 : std::stoi(size.substr(colon + 1)));
  }
  if (sizes.empty()) sizes = {{1000, 20}, {10000, 20}};
  std::printf("| cameras |    edges | method                 |   wall s | vs L2    |  peak MB | median ° |   mean ° |    max ° |\n");
  std::printf("|--------:|---------:|------------------------|---------:|---------:|---------:|---------:|---------:|---------:|\n");
  for (const auto& [n, degree] : sizes) {
    const colmapx::testing::SyntheticGraph graph = colmapx::testing::MakeGraph(n, degree, 1.0, 0.05, 42);
    double l2_seconds = 0.0;
    Row(
        "chordal L2 (baseline)", n, graph.edges.size(), [&] { return colmapx::ChordalL2Rotations(graph.edges); },
        graph.truth, 0.0, &l2_seconds);
    colmapx::RotationAveragingOptions options;
    Row(
        "robust (ours)", n, graph.edges.size(),
        [&] { return colmapx::AverageRotations(graph.edges, options).cam_from_world; }, graph.truth, l2_seconds,
        nullptr);
    options.num_threads = 2;
    Row(
        "robust, 2 threads", n, graph.edges.size(),
        [&] { return colmapx::AverageRotations(graph.edges, options).cam_from_world; }, graph.truth, l2_seconds,
        nullptr);
    options.num_threads = 1;
    options.refine_with_ceres = false;
    Row(
        "robust, no Ceres stage", n, graph.edges.size(),
        [&] { return colmapx::AverageRotations(graph.edges, options).cam_from_world; }, graph.truth, l2_seconds,
        nullptr);
  }
  return 0;
}
