#include "plugin/commands/command_registry.h"

#include "exe/colmap.h"
#include "model/memory_reuse.h"

namespace colmapx {
namespace {

// The commands that run LibTorch networks keep freed memory for reuse (model/memory_reuse.h).
template <int (*Command)(int, char**)>
int WithFreedMemoryReuse(int argc, char** argv) {
  KeepFreedMemoryForReuse();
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
  colmap::RegisterCommand("rotation_estimator", &WithFreedMemoryReuse<RunRotationEstimator>);
  colmap::RegisterCommand("attention_map_renderer", &WithFreedMemoryReuse<RunAttentionMapRenderer>);
  colmap::RegisterCommand("rotation_model_evaluator", &WithFreedMemoryReuse<RunRotationModelEvaluator>);
  colmap::RegisterCommand("rotation_model_trainer", &WithFreedMemoryReuse<RunRotationModelTrainer>);
  colmap::RegisterCommand("rotation_prior_estimator", &WithFreedMemoryReuse<RunRotationPriorEstimator>);
  colmap::RegisterCommand("rotation_prior_exporter", &RunRotationPriorExporter);
  colmap::RegisterCommand("rotation_prior_importer", &RunRotationPriorImporter);
  colmap::RegisterCommand("view_graph_analyzer", &RunViewGraphAnalyzer);
}

}  // namespace colmapx
