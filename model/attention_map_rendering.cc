#include "model/attention_map_rendering.h"

#include <stdexcept>

#include <torch/torch.h>

#include "common/file_checks.h"
#include "common/option_checks.h"
#include "model/image_io.h"
#include "model/network_input.h"
#include "model/rotation_weights.h"
#include "model/shipped_weights.h"

namespace colmapx {

void AttentionMapOptions::Check() const {
  CheckOptionNonNegative("focal_length1", focal_length1);
  CheckOptionNonNegative("focal_length2", focal_length2);
  if (layer < -1) ThrowInvalidOption("layer", ">= -1", layer);
  if (query_x >= 0.0) CheckOptionNonNegative("query_y", query_y);
  picture.Check();
}

AttentionMapSummary RenderAttentionMapOfPair(const std::string& image_path1, const std::string& image_path2,
                                             const std::string& output_path, const AttentionMapOptions& options) {
  RequireOutputApartFromInputs(output_path, {image_path1, image_path2, options.weights});
  torch::NoGradGuard no_grad;
  LoadedRotationNetwork loaded = LoadRotationWeights(ResolveWeightsPath(options.weights));
  const RotationNetworkConfig& config = loaded.network->config;
  const int size = config.image_size;
  const double fov_deg = loaded.sidecar.fov_deg;
  const cv::Mat original1 = ReadColorImage(image_path1);
  const cv::Mat crop1 = NetworkCropOfImage(original1, size, fov_deg, options.focal_length1);
  const cv::Mat crop2 = NetworkCropOfImage(ReadColorImage(image_path2), size, fov_deg, options.focal_length2);
  const auto input = [](const cv::Mat& crop) { return NormalizeForNetwork(RgbTensorFromImage(crop).unsqueeze(0)); };
  const auto weights_per_layer = loaded.network->EncoderAttention(input(crop1), input(crop2));

  AttentionMapSummary summary;
  summary.num_layers = static_cast<int>(weights_per_layer.size());
  if (options.layer >= summary.num_layers) {
    throw std::invalid_argument("--layer " + std::to_string(options.layer) + ": the encoder has " +
                                std::to_string(summary.num_layers) + " layers");
  }
  summary.layer = options.layer < 0 ? summary.num_layers - 1 : options.layer;
  AttentionPicture picture = options.picture;
  if (options.query_x >= 0.0) {
    if (options.query_x >= original1.cols || options.query_y >= original1.rows) {
      throw std::invalid_argument("--query_x/--query_y outside " + image_path1);
    }
    const cv::Point2d in_crop =
        NetworkCropPixel(original1.size(), size, fov_deg, options.focal_length1, options.query_x, options.query_y);
    picture.query_token = TokenUnderPixel(in_crop.x, in_crop.y, size, config.FeatureSize());
  }
  summary.query_token = picture.query_token;
  const auto& [one_to_two, two_to_one] = weights_per_layer[summary.layer];
  WritePngAtomically(output_path, RenderAttentionPicture(crop1, crop2, one_to_two[0], two_to_one[0], picture));
  return summary;
}

}  // namespace colmapx
