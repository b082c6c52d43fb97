// Weights + sidecar: bit-identical reload, wrong preset, truncated files and damaged sidecars refused.
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "model/rotation_weights.h"
#include "model/shipped_weights.h"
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
  EXPECT_EQ(loaded.sidecar.json.at("training_command"), "test");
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

// Damaged sidecars are named errors before any network is built: a size far beyond any network's (which
// used to ask LibTorch for gigabytes), an unusable calibration, a field of view that is not a number, another
// format, no config, an overlap specialist without weights or angle. The shipped sidecars of both formats pass.
TEST(RotationWeights, DamagedSidecarsAreRefusedBeforeAnyNetworkIsBuilt) {
  for (const char* shipped : {"compact.pt", "densecorrvol_compact.pt"}) {
    const WeightsSidecar sidecar = ReadWeightsSidecar(SidecarPath(ResolveWeightsPath("", shipped)));
    EXPECT_EQ(sidecar.is_densecorrvol, std::string(shipped).rfind("densecorrvol", 0) == 0) << shipped;
    EXPECT_EQ(sidecar.fov_deg, kNetworkFovDeg);
  }
  std::ifstream stream(SidecarPath(ResolveWeightsPath("")));
  const nlohmann::json good = nlohmann::json::parse(stream);
  const auto refused = [&](const std::function<void(nlohmann::json*)>& damage, const std::string& message) {
    nlohmann::json sidecar = good;
    damage(&sidecar);
    ExpectErrorMentions([&] { ParseWeightsSidecar(sidecar.dump(), "damaged.pt.json"); }, {"damaged.pt.json", message});
  };
  refused([](nlohmann::json* s) { (*s)["config"]["model_dim"] = 1 << 30; }, "model_dim must be in [1, 8192]");
  refused([](nlohmann::json* s) { (*s)["config"]["stage_blocks"] = {1, 0, 2}; }, "stage_blocks");
  // Found by fuzz_weights_sidecar: a number beyond int's range was cast to int (undefined behaviour).
  refused([](nlohmann::json* s) { (*s)["config"]["stage_blocks"] = {7.7e104, 2, 2}; }, "expected an integer");
  refused([](nlohmann::json* s) { (*s)["config"]["model_dim"] = 96.5; }, "expected an integer");
  refused([](nlohmann::json* s) { (*s)["config"]["model_dim"] = 4294967392LL; }, "expected an integer");
  refused([](nlohmann::json* s) { (*s)["config"]["preset"] = 7; }, "'preset' has the wrong type");
  refused([](nlohmann::json* s) { (*s)["sigma_calibration"] = {{"scale", -1.0}, {"offset_deg", 2.0}}; },
          "scale must be in (0, 1e6)");
  refused([](nlohmann::json* s) { (*s)["sigma_calibration"] = {{"scale", 1.0}}; }, "sigma_calibration");
  refused([](nlohmann::json* s) { (*s)["input"]["fov_deg"] = "wide"; }, "input.fov_deg is not a number");
  refused([](nlohmann::json* s) { (*s)["format"] = "something else v9"; }, "not a colmap-extended weights sidecar");
  refused([](nlohmann::json* s) { s->erase("config"); }, "no config");
  const auto specialist = [](const nlohmann::json& value) {
    return [value](nlohmann::json* s) { (*s)["overlap_specialist"] = value; };
  };
  refused(specialist("overlap.pt"), "overlap_specialist is not a JSON object");
  refused(specialist({{"max_predicted_angle_deg", 75}}), "overlap_specialist.weights must name a weights file");
  refused(specialist({{"weights", "o.pt"}, {"max_predicted_angle_deg", 0}}),
          "max_predicted_angle_deg must be in (0, 180]");
  refused(specialist({{"weights", "o.pt"}, {"max_predicted_angle_deg", "75"}}),
          "max_predicted_angle_deg must be in (0, 180]");
  ExpectErrorMentions([&] { ParseWeightsSidecar("[1, 2", "cut.pt.json"); }, {"cut.pt.json", "not valid JSON"});
}

}  // namespace
}  // namespace colmapx
