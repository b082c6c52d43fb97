#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunRotationModelTrainer(int argc, char** argv) {
  std::string train_manifest, output_path;
  TrainingRunOptions training;
  colmap::OptionManager options;
  options.AddRequiredOption("train_manifest", &train_manifest, "pairs.csv, or several separated by commas");
  options.AddRequiredOption("output_path", &output_path, "weights file (a .json sidecar is written beside it)");
  AddTrainingRunOptions(options, &training);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_model_trainer", [&] {
    training.Check();
    RunTrainingStage(train_manifest, output_path, JoinedCommandLine(argc, argv), training);
  });
}

}  // namespace colmapx
