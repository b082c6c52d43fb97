// Weights + sidecar: bit-identical reload, wrong preset and truncated files refused.
#include <filesystem>

#include <gtest/gtest.h>

#include "model/rotation_weights.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;
using testing::ScratchFolder;

TEST(RotationWeights, ReloadIsBitIdenticalAndBadFilesAreRejected) {
  const fs::path folder = ScratchFolder("rotation_weights");
  torch::manual_seed(4);
  RotationNetwork network(RotationNetworkConfig::Compact());
  network->eval();
  const std::string path = (folder / "compact.pt").string();
  SaveRotationWeights(network, path, {{"training_command", "test"}});
  const LoadedRotationNetwork loaded = LoadRotationWeights(path, "compact");
  EXPECT_EQ(loaded.sidecar.at("training_command"), "test");
  const torch::Tensor a = torch::randn({2, 3, 128, 128}), b = torch::randn({2, 3, 128, 128});
  torch::NoGradGuard no_grad;
  RotationNetwork reloaded = loaded.network;
  EXPECT_TRUE(torch::equal(network(a, b), reloaded(a, b)));

  ExpectErrorMentions([&] { LoadRotationWeights(path, "paper"); }, {"compact.pt", "preset 'compact'", "'paper'"});
  const std::string truncated = (folder / "truncated.pt").string();
  fs::copy_file(path, truncated);
  fs::copy_file(SidecarPath(path), SidecarPath(truncated));
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  ExpectErrorMentions([&] { LoadRotationWeights(truncated); }, {"truncated.pt", "cannot load"});
  fs::remove(SidecarPath(truncated));
  ExpectErrorMentions([&] { LoadRotationWeights(truncated); }, {"truncated.pt.json", "missing sidecar"});
}

}  // namespace
}  // namespace colmapx
