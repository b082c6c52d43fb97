// What the cascade knows about a pair beyond what it outputs: for each pair of the chosen overlap classes,
// in both orders, the refined quaternion query the head reads (RotationNetworkImpl::PairFeatures), the
// head's hidden layer and its output quaternion, written as one float32 row per pair to a .npy file, with
// the pair ids beside it (OUTPUT.ids). scripts/none_yaw_probe.sh trains classifiers on them.
//   pair_feature_dump WEIGHTS MANIFEST CLASSES(Large,Small,None) OUTPUT.npy
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "common/atomic_file.h"
#include "model/image_io.h"
#include "model/network_input.h"
#include "model/pair_manifest.h"
#include "model/rotation_weights.h"

namespace colmapx {
namespace {

torch::Tensor PairRow(RotationNetworkImpl& network, const torch::Tensor& tokens1, const torch::Tensor& tokens2) {
  const torch::Tensor features = network.PairFeatures(tokens1, tokens2);
  const torch::Tensor hidden = torch::relu(network.head1(features));
  return torch::cat({features, hidden, network.HeadOutput(features)}, 1);
}

std::string NpyHeader(int64_t rows, int64_t columns) {
  std::ostringstream dict;
  dict << "{'descr': '<f4', 'fortran_order': False, 'shape': (" << rows << ", " << columns << "), }";
  std::string header = dict.str();
  header.append(63 - (10 + header.size()) % 64, ' ');  // magic + version + length + header + \n: 64-aligned
  header += '\n';
  const uint16_t length = static_cast<uint16_t>(header.size());
  return std::string("\x93NUMPY\x01\x00", 8) + std::string(reinterpret_cast<const char*>(&length), 2) + header;
}

void Run(const std::string& weights, const std::string& manifest, const std::string& classes,
         const std::string& output) {
  std::set<OverlapClass> wanted;
  std::stringstream names(classes);
  for (std::string name; std::getline(names, name, ',');) wanted.insert(OverlapClassFromName(name));
  LoadedRotationNetwork loaded = LoadRotationWeights(weights);
  RotationNetworkImpl& network = *loaded.network;
  if (network.config.UsesYawPitchBins())
    throw std::runtime_error(weights + ": a yaw/pitch bins head; the probe reads quaternion heads");
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> rows;
  std::string ids;
  for (const PairRecord& pair : ReadPairManifest(manifest)) {
    if (!wanted.count(pair.overlap)) continue;
    const torch::Tensor tokens1 =
        network.Embed(NormalizeForNetwork(RgbTensorFromImage(ReadColorImage(pair.image1_path))));
    const torch::Tensor tokens2 =
        network.Embed(NormalizeForNetwork(RgbTensorFromImage(ReadColorImage(pair.image2_path))));
    rows.push_back(torch::cat({PairRow(network, tokens1, tokens2), PairRow(network, tokens2, tokens1)}, 1));
    ids += pair.pair_id + "\n";
  }
  if (rows.empty()) throw std::runtime_error(manifest + ": no pairs of the classes " + classes);
  const torch::Tensor matrix = torch::cat(rows, 0).to(torch::kFloat32).contiguous();
  std::string content = NpyHeader(matrix.size(0), matrix.size(1));
  content.append(reinterpret_cast<const char*>(matrix.data_ptr<float>()), matrix.numel() * sizeof(float));
  WriteFileAtomically(output + ".ids", ids);
  WriteFileAtomically(output, content);
  std::cout << "[pair_feature_dump] " << output << ": " << matrix.size(0) << " pairs x " << matrix.size(1) << "\n";
}

}  // namespace
}  // namespace colmapx

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: " << argv[0] << " WEIGHTS MANIFEST CLASSES OUTPUT.npy\n";
    return 2;
  }
  try {
    colmapx::Run(argv[1], argv[2], argv[3], argv[4]);
  } catch (const std::exception& error) {
    std::cerr << "[pair_feature_dump] " << error.what() << "\n";
    return 1;
  }
  return 0;
}
