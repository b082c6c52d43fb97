#include <iostream>
#include <string>

#include "plugin/commands/network_command_registry.h"
#include "plugin/commands/command_support.h"
#include "plugin/commands/network_option_registration.h"

namespace colmapx {

int RunAttentionMapRenderer(int argc, char** argv) {
  std::string image_path1, image_path2, output_path;
  AttentionMapOptions attention;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path1", &image_path1);
  options.AddRequiredOption("image_path2", &image_path2);
  options.AddRequiredOption("output_path", &output_path, "PNG file");
  AddAttentionMapOptions(options, &attention);
  options.Parse(argc, argv);
  return RunCommandBody("attention_map_renderer", [&] {
    attention.Check();
    const AttentionMapSummary drawn = RenderAttentionMapOfPair(image_path1, image_path2, output_path, attention);
    std::cout << "[attention_map_renderer] encoder layer " << drawn.layer << " of " << drawn.num_layers
              << (drawn.query_token >= 0 ? ", query token " + std::to_string(drawn.query_token) : "") << " -> "
              << output_path << std::endl;
  });
}

}  // namespace colmapx
