#include "plugin/commands/network_command_registry.h"

#include <map>
#include <stdexcept>

#include "exe/colmap.h"
#include "model/cpu_kernels.h"
#include "model/memory_reuse.h"

namespace colmapx {
namespace {

// The commands that run LibTorch networks keep freed memory for reuse (model/memory_reuse.h) and run
// LibTorch's AVX512 kernels where the CPU has them (model/cpu_kernels.h).
template <int (*Command)(int, char**)>
int WithLibTorchSettings(int argc, char** argv) {
  KeepFreedMemoryForReuse();
  PreferAvx512Kernels();
  return Command(argc, argv);
}

}  // namespace

void RegisterPluginCommandsWithNetworks() {
  static const std::map<std::string, CommandFunction> network_commands = {
      {"attention_map_renderer", &WithLibTorchSettings<RunAttentionMapRenderer>},
      {"bridge_vote_calibrator", &RunBridgeVoteCalibrator},
      {"bridged_reconstructor", &WithLibTorchSettings<RunBridgedReconstructor>},
      {"panorama_pair_generator", &RunPanoramaPairGenerator},
      {"rotation_estimator", &WithLibTorchSettings<RunRotationEstimator>},
      {"rotation_model_averager", &WithLibTorchSettings<RunRotationModelAverager>},
      {"rotation_model_evaluator", &WithLibTorchSettings<RunRotationModelEvaluator>},
      {"rotation_model_trainer", &WithLibTorchSettings<RunRotationModelTrainer>},
      {"rotation_prior_estimator", &WithLibTorchSettings<RunRotationPriorEstimator>},
  };
  for (const PluginCommand& command : PluginCommands()) {
    if (command.run_without_network != nullptr) {
      colmap::RegisterCommand(command.name, command.run_without_network);
      continue;
    }
    const auto network_command = network_commands.find(command.name);
    if (network_command == network_commands.end()) {
      throw std::logic_error("network command " + command.name + " has no function");
    }
    colmap::RegisterCommand(command.name, network_command->second);
  }
}

}  // namespace colmapx
