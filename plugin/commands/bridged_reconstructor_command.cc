#include <iostream>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunBridgedReconstructor(int argc, char** argv) {
  std::string image_path, workspace_path;
  BridgedReconstructionOptions reconstruction;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path", &image_path);
  options.AddRequiredOption("workspace_path", &workspace_path, "new folder: database.db, sparse/, summary, pictures");
  AddBridgedReconstructionOptions(options, &reconstruction);
  options.Parse(argc, argv);
  return RunCommandBody("bridged_reconstructor", [&] {
    reconstruction.Check();
    if (!options.Check()) throw std::invalid_argument("invalid COLMAP option (see the message above)");
    const BridgedReconstruction result = RunBridgedReconstruction(image_path, workspace_path, options, reconstruction);
    std::cout << result.summary_markdown << "\nOutputs:";
    for (const std::string& output : result.outputs) std::cout << " " << output;
    std::cout << std::endl;
  });
}

}  // namespace colmapx
