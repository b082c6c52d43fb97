// The attention_map_renderer command's job: the cross-image encoder's attention for a pair of images as a
// PNG (the paper's Fig. 5), the network's two crops side by side, each under a heat map.
#pragma once

#include <string>

#include "model/attention_maps.h"

namespace colmapx {

struct AttentionMapOptions {
  std::string weights;         // empty: the shipped weights
  double focal_length1 = 0.0;  // pixels; 0: unknown
  double focal_length2 = 0.0;
  int layer = -1;  // encoder layer, 0 first; -1: the last
  // Pixel of image 1 (as given) whose token's attention over image 2 is shown; query_x < 0: none (each
  // panel then shows the attention its tokens receive).
  double query_x = -1.0;
  double query_y = -1.0;
  AttentionPicture picture;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct AttentionMapSummary {
  int layer = 0;  // the layer drawn
  int num_layers = 0;
  int query_token = -1;  // -1: no query
};

// Throws std::invalid_argument for a layer or query outside the network or image, std::runtime_error
// naming a file that cannot be read or written.
AttentionMapSummary RenderAttentionMapOfPair(const std::string& image_path1, const std::string& image_path2,
                                             const std::string& output_path, const AttentionMapOptions& options);

}  // namespace colmapx
