#include "plugin/commands.h"

#include "exe/colmap.h"

namespace colmapx {

void RegisterPluginCommands() {
  colmap::RegisterCommand("bridged_reconstructor", &RunBridgedReconstructor);
  colmap::RegisterCommand("model_bridger", &RunModelBridger);
  colmap::RegisterCommand("panorama_pair_generator", &RunPanoramaPairGenerator);
  colmap::RegisterCommand("prior_pair_selector", &RunPriorPairSelector);
  colmap::RegisterCommand("rotation_averager", &RunRotationAverager);
  colmap::RegisterCommand("rotation_estimator", &RunRotationEstimator);
  colmap::RegisterCommand("attention_map_renderer", &RunAttentionMapRenderer);
  colmap::RegisterCommand("rotation_model_evaluator", &RunRotationModelEvaluator);
  colmap::RegisterCommand("rotation_model_trainer", &RunRotationModelTrainer);
  colmap::RegisterCommand("rotation_prior_estimator", &RunRotationPriorEstimator);
  colmap::RegisterCommand("rotation_prior_exporter", &RunRotationPriorExporter);
  colmap::RegisterCommand("rotation_prior_importer", &RunRotationPriorImporter);
  colmap::RegisterCommand("view_graph_analyzer", &RunViewGraphAnalyzer);
}

}  // namespace colmapx
