#include <iostream>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunRotationEstimator(int argc, char** argv) {
  std::string image_path1, image_path2, output_path;
  ImagePairRotationOptions estimation;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path1", &image_path1);
  options.AddRequiredOption("image_path2", &image_path2);
  options.AddDefaultOption("output_path", &output_path, "JSON file; the JSON is printed either way");
  AddImagePairRotationOptions(options, &estimation);
  options.Parse(argc, argv);
  return RunCommandBody("rotation_estimator", [&] {
    estimation.Check();
    std::cout << EstimateImagePairRotation(image_path1, image_path2, output_path, estimation).dump(2) << std::endl;
  });
}

}  // namespace colmapx
