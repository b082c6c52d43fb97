// Does the cascade's cross-image attention find corresponding points? For every token of image 1 whose
// centre ray, turned by the pair's true rotation, lands inside image 2, the stage's head-averaged
// attention over image 2's tokens is compared with the token it lands on: how often its argmax lies within
// one token of it (a 3 x 3 neighbourhood) and how much attention mass falls there, each beside what
// attention that ignores the content would score. A network that estimates the rotation by matching has
// to do this on overlapping pairs; one that only reads each image's horizon does not.
#pragma once

#include <string>
#include <vector>

#include "model/rotation_network.h"
#include "model/rotation_training.h"

namespace colmapx {

struct AttentionCorrespondence {
  std::string stage;            // "decoder0", "encoder1", ...
  int64_t num_tokens = 0;           // image-1 tokens with a correspondence inside image 2
  double hit_fraction = 0.0;        // argmax within one token of the correspondence
  double mass_near = 0.0;           // mean attention mass within one token of it
  double chance_fraction = 0.0;     // both of these for content-blind attention: the tokens within one / all
  double normalized_entropy = 0.0;  // mean entropy of the attention rows / log(tokens): 1 is uniform
};

// The token of image 2 that token k of image 1 corresponds to under cam2_from_cam1 (row-major over a
// side x side grid of an image_size crop with the given field of view), or -1 when it falls outside.
int CorrespondingToken(const Eigen::Matrix3d& cam2_from_cam1, int token, int side, int image_size, double fov_deg);

// Decoder-0 (image 1 querying image 2) and every encoder layer, over `data`'s pairs (eval mode, fp32).
std::vector<AttentionCorrespondence> MeasureAttentionCorrespondence(RotationNetwork& network, const PairDataset& data,
                                                                    double fov_deg = 90.0, int batch_size = 16);

}  // namespace colmapx
