#include <iostream>

#include "common/atomic_file.h"
#include "plugin/commands/command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/option_registration.h"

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
    RequireImagePairRotationOutputApart(output_path, image_path1, image_path2, estimation);
    const std::string text = EstimateImagePairRotation(image_path1, image_path2, estimation).dump(2) + "\n";
    if (!output_path.empty()) WriteFileAtomically(output_path, text);
    std::cout << text;
  });
}

}  // namespace colmapx
