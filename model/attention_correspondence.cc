#include "model/attention_correspondence.h"

#include <cmath>

#include "common/rotation_conventions.h"
#include "model/network_input.h"
#include "model/panorama_crops.h"
#include "model/quaternion_rows.h"
#include "model/transformer_layers.h"

namespace colmapx {
namespace {

// Head-averaged weights of Decoder-0's first cross-attention, image 1's tokens querying image 2's: (B, N, N).
torch::Tensor Decoder0CrossAttention(RotationNetworkImpl& network, const torch::Tensor& tokens1,
                                     const torch::Tensor& tokens2) {
  auto* layer = network.decoder0->layers[0]->as<torch::nn::TransformerDecoderLayerImpl>();
  return DecoderLayerWithCrossAttention(*layer, tokens1, tokens2).second.mean(1);
}

struct Accumulator {
  int64_t tokens = 0;
  double hits = 0, chance = 0, mass = 0, entropy = 0;

  // weights: (N, N) rows of one pair; targets: per image-1 token its image-2 token or -1.
  void Add(const torch::Tensor& pair_weights, const std::vector<int>& targets, int side) {
    const int n = side * side;
    const torch::Tensor weights = pair_weights.to(torch::kDouble).contiguous();
    const auto w = weights.accessor<double, 2>();
    for (int k = 0; k < n; ++k) {
      const int target = targets[k];
      if (target < 0) continue;
      const int tr = target / side, tc = target % side;
      const auto near = [&](int token) { return std::abs(token / side - tr) <= 1 && std::abs(token % side - tc) <= 1; };
      int neighbours = 0, argmax = 0;
      double near_mass = 0.0, row_entropy = 0.0;
      for (int j = 0; j < n; ++j) {
        if (w[k][j] > w[k][argmax]) argmax = j;
        if (w[k][j] > 0.0) row_entropy -= w[k][j] * std::log(w[k][j]);
        if (!near(j)) continue;
        ++neighbours;
        near_mass += w[k][j];
      }
      ++tokens;
      hits += near(argmax) ? 1.0 : 0.0;
      chance += static_cast<double>(neighbours) / n;
      mass += near_mass;
      entropy += row_entropy / std::log(static_cast<double>(n));
    }
  }

  AttentionCorrespondence Result(const std::string& stage) const {
    AttentionCorrespondence result;
    result.stage = stage;
    result.num_tokens = tokens;
    if (tokens == 0) return result;
    result.hit_fraction = hits / tokens;
    result.chance_fraction = chance / tokens;
    result.mass_near = mass / tokens;
    result.normalized_entropy = entropy / tokens;
    return result;
  }
};

}  // namespace

int CorrespondingToken(const Eigen::Matrix3d& cam2_from_cam1, int token, int side, int image_size, double fov_deg) {
  const double focal = CropFocalLengthPx(image_size, fov_deg), centre = 0.5 * image_size;
  const double stride = static_cast<double>(image_size) / side;
  const Eigen::Vector3d ray1(((token % side + 0.5) * stride - centre) / focal,
                             ((token / side + 0.5) * stride - centre) / focal, 1.0);
  const Eigen::Vector3d ray2 = cam2_from_cam1 * ray1;
  if (ray2.z() <= 0.0) return -1;
  const double u = focal * ray2.x() / ray2.z() + centre, v = focal * ray2.y() / ray2.z() + centre;
  if (u < 0.0 || v < 0.0 || u >= image_size || v >= image_size) return -1;
  return static_cast<int>(v / stride) * side + static_cast<int>(u / stride);
}

std::vector<AttentionCorrespondence> MeasureAttentionCorrespondence(RotationNetwork& network, const PairDataset& data,
                                                                    double fov_deg, int batch_size) {
  torch::NoGradGuard no_grad;
  network->eval();
  const int side = network->config.FeatureSize(), image_size = network->config.image_size;
  const int num_stages = 1 + network->config.encoder_layers;
  std::vector<Accumulator> stages(num_stages);
  for (int64_t begin = 0; begin < data.size(); begin += batch_size) {
    const int64_t end = std::min<int64_t>(begin + batch_size, data.size());
    const torch::Tensor images1 = NormalizeForNetwork(data.images1.slice(0, begin, end));
    const torch::Tensor images2 = NormalizeForNetwork(data.images2.slice(0, begin, end));
    const torch::Tensor tokens1 = network->Embed(images1), tokens2 = network->Embed(images2);
    std::vector<torch::Tensor> weights = {Decoder0CrossAttention(*network, tokens1, tokens2)};
    const auto [decoded1, decoded2] = network->DecodeAgainstEachOther(tokens1, tokens2);
    for (const auto& layer : network->encoder->AttentionWeights(decoded1, decoded2)) weights.push_back(layer.first);
    for (int64_t b = begin; b < end; ++b) {
      const Eigen::Matrix3d rotation = RotationMatrixFromQuaternion(QuaternionOfRow(data.cam2_from_cam1, b));
      std::vector<int> targets(side * side);
      for (int k = 0; k < side * side; ++k) targets[k] = CorrespondingToken(rotation, k, side, image_size, fov_deg);
      for (int s = 0; s < num_stages; ++s) stages[s].Add(weights[s][b - begin], targets, side);
    }
  }
  std::vector<AttentionCorrespondence> results = {stages[0].Result("decoder0")};
  for (int s = 1; s < num_stages; ++s) results.push_back(stages[s].Result("encoder" + std::to_string(s)));
  return results;
}

}  // namespace colmapx
