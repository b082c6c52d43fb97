#include <iostream>

#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"
#include "plugin/sfm/bridged_model_refinement.h"

namespace colmapx {

int RunModelBridger(int argc, char** argv) {
  std::string database_path, image_path, input_path, output_path;
  ModelBridgingOptions bridging;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("image_path", &image_path);
  options.AddRequiredOption("input_path", &input_path, "folder of sparse models");
  options.AddRequiredOption("output_path", &output_path, "folder for the bridged model and bridges.json");
  AddModelBridgingOptions(options, &bridging);
  options.AddMapperOptions();
  AddBridgedModelAdjustmentOptions(options);
  options.Parse(argc, argv);
  return RunCommandBody("model_bridger", [&] {
    bridging.Check();
    if (!options.mapper->Check() || !options.bundle_adjustment->Check()) {
      throw std::invalid_argument("invalid Mapper.* or BundleAdjustment.* option (see the message above)");
    }
    BridgeModelsIntoFolder(database_path, image_path, input_path, output_path, bridging, *options.mapper,
                           *options.bundle_adjustment);
    std::cout << "Bridged model and bridges.json: " << output_path << std::endl;
  });
}

}  // namespace colmapx
