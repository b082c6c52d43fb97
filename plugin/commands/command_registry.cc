#include "plugin/commands/command_registry.h"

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

void RegisterPluginCommands() {
  colmap::RegisterCommand("bridged_reconstructor", &RunBridgedReconstructor);
  colmap::RegisterCommand("bundle_adjuster", &RunBundleAdjuster);
  colmap::RegisterCommand("model_bridger", &RunModelBridger);
  colmap::RegisterCommand("panorama_pair_generator", &RunPanoramaPairGenerator);
  colmap::RegisterCommand("prior_pair_selector", &RunPriorPairSelector);
  colmap::RegisterCommand("rotation_averager", &RunRotationAverager);
  colmap::RegisterCommand("rotation_estimator", &WithLibTorchSettings<RunRotationEstimator>);
  colmap::RegisterCommand("attention_map_renderer", &WithLibTorchSettings<RunAttentionMapRenderer>);
  colmap::RegisterCommand("rotation_model_evaluator", &WithLibTorchSettings<RunRotationModelEvaluator>);
  colmap::RegisterCommand("rotation_model_trainer", &WithLibTorchSettings<RunRotationModelTrainer>);
  colmap::RegisterCommand("rotation_prior_estimator", &WithLibTorchSettings<RunRotationPriorEstimator>);
  colmap::RegisterCommand("rotation_prior_exporter", &RunRotationPriorExporter);
  colmap::RegisterCommand("rotation_prior_importer", &RunRotationPriorImporter);
  colmap::RegisterCommand("view_graph_analyzer", &RunViewGraphAnalyzer);
}

}  // namespace colmapx
