// The commands colmap-extended adds to COLMAP's command table: one thin file per command in this folder
// (options, one library call, printing). colmap-extended itself does not load LibTorch (loading it costs
// about 0.6 s per process): it forwards the commands that run a network to colmap-extended-networks,
// installed beside it, which has every command (network_command_registry.h).
#pragma once

#include <string>
#include <vector>

namespace colmapx {

using CommandFunction = int (*)(int argc, char** argv);

struct PluginCommand {
  std::string name;
  CommandFunction run_without_network;  // nullptr: the command runs a network
};

// Every plugin command in the order of `help`; `bundle_adjuster` replaces the stock one (same options, plus
// rotation priors).
const std::vector<PluginCommand>& PluginCommands();

// Adds every plugin command to COLMAP's command table (colmap_patches/0001), the network commands as a call
// of colmap-extended-networks with the same arguments.
void RegisterPluginCommands();

int RunBundleAdjuster(int argc, char** argv);
int RunModelBridger(int argc, char** argv);
int RunPriorPairSelector(int argc, char** argv);
int RunRotationAverager(int argc, char** argv);
int RunRotationPriorExporter(int argc, char** argv);
int RunRotationPriorImporter(int argc, char** argv);
int RunViewGraphAnalyzer(int argc, char** argv);

}  // namespace colmapx
