#include "plugin/commands/command_registry.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "exe/colmap.h"

namespace colmapx {
namespace {

constexpr char kNetworksExecutable[] = "colmap-extended-networks";

// /proc/self/exe names the executable itself, symbolic links resolved: the networks executable is found
// beside the installed colmap-extended however it was called.
std::filesystem::path NetworksExecutable() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path(kNetworksExecutable) : self.parent_path() / kNetworksExecutable;
}

// COLMAP hands a command argv with argv[0] the program and the command's options after it.
int RunInNetworksExecutable(const std::string& command, int argc, char** argv) {
  const std::string networks = NetworksExecutable().string();
  std::vector<char*> arguments = {const_cast<char*>(networks.c_str()), const_cast<char*>(command.c_str())};
  for (int i = 1; i < argc; ++i) arguments.push_back(argv[i]);
  arguments.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  execv(networks.c_str(), arguments.data());
  std::fprintf(stderr, "%s: the command runs a network and is run by %s, which cannot be executed: %s\n",
               command.c_str(), networks.c_str(), std::strerror(errno));
  return EXIT_FAILURE;
}

}  // namespace

const std::vector<PluginCommand>& PluginCommands() {
  static const std::vector<PluginCommand> commands = {
      {"attention_map_renderer", nullptr},
      {"bridge_vote_calibrator", nullptr},
      {"bridged_reconstructor", nullptr},
      {"bundle_adjuster", &RunBundleAdjuster},
      {"model_bridger", &RunModelBridger},
      {"panorama_pair_generator", nullptr},
      {"prior_pair_selector", &RunPriorPairSelector},
      {"rotation_averager", &RunRotationAverager},
      {"rotation_estimator", nullptr},
      {"rotation_model_averager", nullptr},
      {"rotation_model_evaluator", nullptr},
      {"rotation_model_trainer", nullptr},
      {"rotation_prior_estimator", nullptr},
      {"rotation_prior_exporter", &RunRotationPriorExporter},
      {"rotation_prior_importer", &RunRotationPriorImporter},
      {"view_graph_analyzer", &RunViewGraphAnalyzer},
  };
  return commands;
}

void RegisterPluginCommands() {
  for (const PluginCommand& command : PluginCommands()) {
    if (command.run_without_network != nullptr) {
      colmap::RegisterCommand(command.name, command.run_without_network);
    } else {
      const std::string name = command.name;
      colmap::RegisterCommand(name, [name](int argc, char** argv) { return RunInNetworksExecutable(name, argc, argv); });
    }
  }
}

}  // namespace colmapx
