// Averages of weights files: each tensor the weighted sum of the inputs', the sidecar records them, and
// inputs that cannot average are named errors that write nothing.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "model/dense_correlation_network.h"
#include "model/rotation_weights.h"
#include "model/weights_averaging.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;

std::string SavedNetwork(const fs::path& folder, const std::string& name, int seed,
                         const RotationNetworkConfig& config = RotationNetworkConfig::Compact()) {
  torch::manual_seed(seed);
  RotationNetwork network(config);
  const std::string path = (folder / name).string();
  SaveRotationWeights(network, path, {{"training_command", name}, {"step", seed}});
  return path;
}

TEST(WeightsAveraging, EveryTensorIsTheWeightedSumAndTheSidecarNamesTheInputs) {
  const fs::path folder = testing::ScratchFolder("weights_averaging/sum");
  const std::string a = SavedNetwork(folder, "a.pt", 1), b = SavedNetwork(folder, "b.pt", 2);
  nlohmann::json routed_b = ReadWeightsSidecar(SidecarPath(b)).json;  // the last input routes to a specialist
  routed_b["overlap_specialist"] = {{"weights", "a.pt"}, {"max_predicted_angle_deg", 75.0}};
  WriteRotationSidecar(b, routed_b);
  const std::string average = (folder / "average.pt").string();
  AverageWeightsFiles({{a, 0.25}, {b, 0.75}}, average);

  const LoadedRotationNetwork loaded_a = LoadRotationWeights(a), loaded_b = LoadRotationWeights(b);
  const LoadedRotationNetwork loaded = LoadRotationWeights(average);
  const auto parameters_a = loaded_a.network->named_parameters(), parameters_b = loaded_b.network->named_parameters();
  int compared = 0;
  for (const auto& item : loaded.network->named_parameters()) {
    const torch::Tensor expected = 0.25 * parameters_a[item.key()] + 0.75 * parameters_b[item.key()];
    EXPECT_TRUE(torch::allclose(item.value(), expected, 1e-6, 1e-7)) << item.key();
    ++compared;
  }
  EXPECT_GT(compared, 50);
  EXPECT_EQ(loaded.sidecar.json.at("training_command"), "b.pt");  // the last input's record
  EXPECT_FALSE(loaded.sidecar.calibration.calibrated);
  EXPECT_FALSE(loaded.sidecar.overlap_specialist);  // an average is one network
  const nlohmann::json& sources = loaded.sidecar.json.at("averaged_from");
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[0].at("path"), a);
  EXPECT_EQ(sources[1].at("fraction"), 0.75);
}

// All of one input and none of the other is that input, bit for bit (the sum is formed in double precision).
TEST(WeightsAveraging, AFractionOfOneReproducesThatInput) {
  const fs::path folder = testing::ScratchFolder("weights_averaging/one");
  const std::string a = SavedNetwork(folder, "a.pt", 3), b = SavedNetwork(folder, "b.pt", 4);
  const std::string average = (folder / "average.pt").string();
  AverageWeightsFiles({{a, 0.0}, {b, 1.0}}, average);
  RotationNetwork expected = LoadRotationWeights(b).network, got = LoadRotationWeights(average).network;
  const torch::Tensor image1 = torch::rand({1, 3, 128, 128}), image2 = torch::rand({1, 3, 128, 128});
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(torch::equal(expected(image1, image2), got(image1, image2)));
}

TEST(WeightsAveraging, InputsThatCannotAverageAreRefusedAndNothingIsWritten) {
  const fs::path folder = testing::ScratchFolder("weights_averaging/refused");
  const std::string a = SavedNetwork(folder, "a.pt", 5), b = SavedNetwork(folder, "b.pt", 6);
  RotationNetworkConfig wider = RotationNetworkConfig::Compact();
  wider.head_hidden_dim *= 2;
  const std::string other_config = SavedNetwork(folder, "wider.pt", 7, wider);
  DenseCorrVolNetwork baseline(DenseCorrVolConfig::Compact());
  const std::string densecorrvol = (folder / "densecorrvol.pt").string();
  SaveDenseCorrVolWeights(baseline, densecorrvol, {});
  const std::string average = (folder / "average.pt").string();

  ExpectErrorMentions([&] { AverageWeightsFiles({{a, 1.0}}, average); }, {"at least two"});
  ExpectErrorMentions([&] { AverageWeightsFiles({{a, 0.4}, {b, 0.5}}, average); }, {"sum to 0.9"});
  ExpectErrorMentions([&] { AverageWeightsFiles({{a, -0.5}, {b, 1.5}}, average); }, {"a.pt", "outside [0, 1]"});
  ExpectErrorMentions([&] { AverageWeightsFiles({{a, 0.5}, {b, 0.5}}, b); }, {"b.pt", "one of the inputs"});
  ExpectErrorMentions(
      [&] {
        AverageWeightsFiles({{a, 0.5}, {other_config, 0.5}}, average);
      },
      {"wider.pt.json", "another network configuration"});
  ExpectErrorMentions([&] { AverageWeightsFiles({{a, 0.5}, {densecorrvol, 0.5}}, average); }, {"densecorrvol.pt"});
  EXPECT_FALSE(fs::exists(average));
  EXPECT_TRUE(testing::EntriesStartingWith(folder, "average").empty());
}

// Compact DenseCorrVol networks of these seeds saved in `folder` as d<seed>.pt.
std::vector<std::string> SavedDenseCorrVols(const fs::path& folder, const std::vector<int>& seeds) {
  std::vector<std::string> paths;
  for (int seed : seeds) {
    torch::manual_seed(seed);
    DenseCorrVolNetwork network(DenseCorrVolConfig::Compact());
    paths.push_back((folder / ("d" + std::to_string(seed) + ".pt")).string());
    SaveDenseCorrVolWeights(network, paths.back(), {});
  }
  return paths;
}

// DenseCorrVol files average as well (the baseline's campaign stages).
TEST(WeightsAveraging, DenseCorrVolWeightsAverage) {
  const fs::path folder = testing::ScratchFolder("weights_averaging/densecorrvol");
  const std::vector<std::string> paths = SavedDenseCorrVols(folder, {8, 9});
  const std::string average = (folder / "average.pt").string();
  AverageWeightsFiles({{paths[0], 0.5}, {paths[1], 0.5}}, average);
  const auto first = LoadDenseCorrVolWeights(paths[0]).network->named_parameters();
  const auto second = LoadDenseCorrVolWeights(paths[1]).network->named_parameters();
  for (const auto& item : LoadDenseCorrVolWeights(average).network->named_parameters()) {
    EXPECT_TRUE(torch::allclose(item.value(), 0.5 * (first[item.key()] + second[item.key()]), 1e-6, 1e-7))
        << item.key();
  }
}

// A sidecar written before a config field existed omits it; the configs compare with the defaults filled in
// (the campaign's DenseCorrVol stage 6 against stages 7 and 8).
TEST(WeightsAveraging, ASidecarWithoutLaterFieldsAveragesWithOneThatHasThem) {
  const fs::path folder = testing::ScratchFolder("weights_averaging/older_sidecar");
  const std::vector<std::string> paths = SavedDenseCorrVols(folder, {10, 11});
  const std::string older_sidecar = SidecarPath(paths[0]);
  nlohmann::json sidecar = nlohmann::json::parse(std::ifstream(older_sidecar));
  for (const char* later_field : {"attention_init", "match_displacement", "positional_init", "positional_init_scale"}) {
    ASSERT_EQ(sidecar["config"]["backbone"].erase(later_field), 1u) << later_field;
  }
  std::ofstream(older_sidecar) << sidecar.dump(2);

  const std::string average = (folder / "average.pt").string();
  AverageWeightsFiles({{paths[0], 0.5}, {paths[1], 0.5}}, average);
  EXPECT_EQ(LoadDenseCorrVolWeights(average).network->config.ToJson(), DenseCorrVolConfig::Compact().ToJson());
}

}  // namespace
}  // namespace colmapx
