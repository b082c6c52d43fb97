// The commands that run a network (LibTorch): colmap-extended-networks registers them with the others;
// colmap-extended forwards them to it (command_registry.h).
#pragma once

#include "plugin/commands/command_registry.h"

namespace colmapx {

// Adds every plugin command to COLMAP's command table, in the order of PluginCommands(); each network command
// runs with LibTorch's settings for these commands (freed memory kept for reuse, AVX512 kernels where the
// CPU has them).
void RegisterPluginCommandsWithNetworks();

int RunAttentionMapRenderer(int argc, char** argv);
int RunBridgeVoteCalibrator(int argc, char** argv);
int RunBridgedReconstructor(int argc, char** argv);
int RunPanoramaPairGenerator(int argc, char** argv);
int RunRotationEstimator(int argc, char** argv);
int RunRotationModelAverager(int argc, char** argv);
int RunRotationModelEvaluator(int argc, char** argv);
int RunRotationModelTrainer(int argc, char** argv);
int RunRotationPriorEstimator(int argc, char** argv);

}  // namespace colmapx
