// The commands colmap-extended adds to COLMAP's command table: one thin file per command in this folder
// (options, one library call, printing).
#pragma once

namespace colmapx {

// Adds every plugin command to COLMAP's command table (colmap_patches/0001); `bundle_adjuster` replaces the
// stock one (same options, plus rotation priors).
void RegisterPluginCommands();

int RunBridgedReconstructor(int argc, char** argv);
int RunBundleAdjuster(int argc, char** argv);
int RunModelBridger(int argc, char** argv);
int RunPanoramaPairGenerator(int argc, char** argv);
int RunPriorPairSelector(int argc, char** argv);
int RunRotationAverager(int argc, char** argv);
int RunRotationEstimator(int argc, char** argv);
int RunAttentionMapRenderer(int argc, char** argv);
int RunRotationModelEvaluator(int argc, char** argv);
int RunRotationModelTrainer(int argc, char** argv);
int RunRotationPriorEstimator(int argc, char** argv);
int RunRotationPriorExporter(int argc, char** argv);
int RunRotationPriorImporter(int argc, char** argv);
int RunViewGraphAnalyzer(int argc, char** argv);

}  // namespace colmapx
