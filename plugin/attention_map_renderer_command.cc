// attention_map_renderer: the cross-image encoder's attention for a pair of images as a PNG (the paper's
// Fig. 5): the network's two crops side by side, each under a heat map. Without --query_x/--query_y the
// maps show where each image's queries look in the other (attention received per token); with them, the
// attention of the image-1 token under that pixel (of image 1 as given) over image 2.
#include <cmath>
#include <iostream>

#include <torch/torch.h>

#include "model/attention_maps.h"
#include "model/image_io.h"
#include "model/network_input.h"
#include "model/rotation_weights.h"
#include "plugin/commands.h"
#include "plugin/default_weights.h"
#include "util/option_manager.h"

namespace colmapx {

int RunAttentionMapRenderer(int argc, char** argv) {
  std::string image_path1, image_path2, weights, output_path;
  double focal_length1 = 0.0, focal_length2 = 0.0, fov_deg = 90.0, query_x = -1.0, query_y = -1.0;
  int layer = -1;
  AttentionPicture picture;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path1", &image_path1);
  options.AddRequiredOption("image_path2", &image_path2);
  options.AddRequiredOption("output_path", &output_path, "PNG file");
  options.AddDefaultOption("weights", &weights, "default: the shipped weights");
  options.AddDefaultOption("focal_length1", &focal_length1, "pixels; 0: unknown");
  options.AddDefaultOption("focal_length2", &focal_length2, "pixels; 0: unknown");
  options.AddDefaultOption("fov_deg", &fov_deg, "the network's field of view");
  options.AddDefaultOption("layer", &layer, "encoder layer, 0 first; -1: the last");
  options.AddDefaultOption("query_x", &query_x, "pixel column in image 1; < 0: no query");
  options.AddDefaultOption("query_y", &query_y, "pixel row in image 1");
  options.AddDefaultOption("panel_size", &picture.panel_size);
  options.Parse(argc, argv);
  try {
    torch::NoGradGuard no_grad;
    LoadedRotationNetwork loaded = LoadRotationWeights(ResolveWeightsPath(weights));
    const RotationNetworkConfig& config = loaded.network->config;
    const int size = config.image_size;
    const cv::Mat original1 = ReadColorImage(image_path1);
    const cv::Mat crop1 = NetworkCropOfImage(original1, size, fov_deg, focal_length1);
    const cv::Mat crop2 = NetworkCropOfImage(ReadColorImage(image_path2), size, fov_deg, focal_length2);
    const auto input = [](const cv::Mat& crop) { return NormalizeForNetwork(RgbTensorFromImage(crop).unsqueeze(0)); };
    const auto weights_per_layer = loaded.network->EncoderAttention(input(crop1), input(crop2));
    const int layers = static_cast<int>(weights_per_layer.size());
    if (layer < -1 || layer >= layers) {
      throw std::invalid_argument("--layer " + std::to_string(layer) + ": the encoder has " + std::to_string(layers) + " layers");
    }
    const auto& [one_to_two, two_to_one] = weights_per_layer[layer < 0 ? layers - 1 : layer];
    if (query_x >= 0.0) {
      if (query_x >= original1.cols || query_y < 0.0 || query_y >= original1.rows) {
        throw std::invalid_argument("--query_x/--query_y outside " + image_path1);
      }
      // The crop is the centred square of the network's field of view (model/network_input.h).
      const double side = focal_length1 > 0.0 ? 2.0 * focal_length1 * std::tan(0.5 * fov_deg * M_PI / 180.0)
                                              : std::min(original1.cols, original1.rows);
      const double scale = size / side;
      picture.query_token = TokenUnderPixel(0.5 * size + (query_x - 0.5 * original1.cols) * scale,
                                            0.5 * size + (query_y - 0.5 * original1.rows) * scale, size,
                                            config.FeatureSize());
    }
    WritePngAtomically(output_path, RenderAttentionPicture(crop1, crop2, one_to_two[0], two_to_one[0], picture));
    std::cout << "[attention_map_renderer] encoder layer " << (layer < 0 ? layers - 1 : layer) << " of " << layers
              << (picture.query_token >= 0 ? ", query token " + std::to_string(picture.query_token) : "") << " -> "
              << output_path << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: attention_map_renderer: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
