// Benchmark: robust rotation averaging against the plain chordal L2 solution, in one run, on synthetic
// graphs with about 20 edges per camera, 1 deg noise and 5% outliers. Prints a Markdown table.
//   bench_rotation_averaging [NUM_CAMERAS ...]     (default: 1000 10000)
#include <chrono>
#include <cstdio>
#include <numeric>
#include <string>

#include "priors/rotation_averaging.h"
#include "tests/support/synthetic_view_graph.h"

namespace {

using colmapx::testing::AlignedErrorsDeg;

template <typename Solve>
void Row(const char* method, int cameras, size_t edges, Solve solve,
         const std::unordered_map<colmapx::ImageId, Eigen::Matrix3d>& truth, double baseline_seconds,
         double* seconds_out) {
  const auto start = std::chrono::steady_clock::now();
  const auto rotations = solve();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<double> errors = AlignedErrorsDeg(rotations, truth);
  const double mean = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
  std::printf("| %6d | %7zu | %-22s | %8.2f | %7.2fx | %8.3f | %8.3f | %8.3f |\n", cameras, edges, method, seconds,
              baseline_seconds > 0 ? seconds / baseline_seconds : 1.0, errors[errors.size() / 2], mean, errors.back());
  std::fflush(stdout);
  if (seconds_out) *seconds_out = seconds;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::stoi(argv[i]));
  if (sizes.empty()) sizes = {1000, 10000};
  std::printf("| cameras |   edges | method                 |  wall s | vs L2   | median ° |   mean ° |    max ° |\n");
  std::printf("|--------:|--------:|------------------------|--------:|--------:|---------:|---------:|---------:|\n");
  for (const int n : sizes) {
    const colmapx::testing::SyntheticGraph graph = colmapx::testing::MakeGraph(n, 20, 1.0, 0.05, 42);
    double l2_seconds = 0.0;
    Row(
        "chordal L2 (baseline)", n, graph.edges.size(), [&] { return colmapx::ChordalL2Rotations(graph.edges); },
        graph.truth, 0.0, &l2_seconds);
    colmapx::RotationAveragingOptions options;
    Row(
        "robust (ours)", n, graph.edges.size(),
        [&] { return colmapx::AverageRotations(graph.edges, options).cam_from_world; }, graph.truth, l2_seconds,
        nullptr);
    options.refine_with_ceres = false;
    Row(
        "robust, no Ceres stage", n, graph.edges.size(),
        [&] { return colmapx::AverageRotations(graph.edges, options).cam_from_world; }, graph.truth, l2_seconds,
        nullptr);
  }
  return 0;
}
