#include <iostream>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunPanoramaPairGenerator(int argc, char** argv) {
  std::string input_path, output_path;
  PanoramaPairOptions generation;
  colmap::OptionManager options;
  options.AddRequiredOption("input_path", &input_path, "folder of panoramas or a panoramas.csv");
  options.AddRequiredOption("output_path", &output_path, "new folder: images/ and pairs.csv");
  AddPanoramaPairOptions(options, &generation);
  options.Parse(argc, argv);
  return RunCommandBody("panorama_pair_generator", [&] {
    generation.Check();
    const PanoramaPairSummary summary = GeneratePanoramaPairs(input_path, output_path, generation);
    std::cout << "[panorama_pair_generator] " << summary.num_pairs << " pairs from " << summary.num_panorama_sources
              << " panoramas -> " << summary.manifest_path << std::endl;
  });
}

}  // namespace colmapx
