#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "util/option_manager.h"

#include "common/comma_list.h"
#include "model/weights_averaging.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_command_registry.h"

namespace colmapx {
namespace {

std::vector<WeightsFileShare> Shares(const std::string& input_paths, const std::string& fractions) {
  const std::vector<std::string> paths = SplitCommas(input_paths);
  std::vector<double> shares = ParseCommaSeparatedNumbers("fractions", fractions);
  if (fractions.empty()) shares.assign(paths.size(), 1.0 / paths.size());
  if (shares.size() != paths.size()) {
    throw std::invalid_argument("--fractions: " + std::to_string(shares.size()) + " fractions for " +
                                std::to_string(paths.size()) + " --input_paths");
  }
  std::vector<WeightsFileShare> inputs;
  for (size_t i = 0; i < paths.size(); ++i) inputs.push_back({paths[i], shares[i]});
  return inputs;
}

}  // namespace

int RunRotationModelAverager(int argc, char** argv) {
  std::string input_paths, fractions, output_path;
  colmap::OptionManager options;
  options.AddRequiredOption("input_paths", &input_paths, "weights files of one network configuration, comma-separated");
  options.AddDefaultOption("fractions", &fractions,
                           "each input's share, comma-separated, summing to 1 (default: equal)");
  options.AddRequiredOption("output_path", &output_path, "weights file of the average (+ sidecar)");
  options.Parse(argc, argv);
  return RunCommandBody("rotation_model_averager", [&] {
    const std::vector<WeightsFileShare> inputs = Shares(input_paths, fractions);
    AverageWeightsFiles(inputs, output_path);
    std::cout << "[rotation_model_averager] " << inputs.size() << " weights files -> " << output_path
              << " (uncalibrated: run rotation_model_evaluator --calibrate 1 on validation pairs)" << std::endl;
  });
}

}  // namespace colmapx
