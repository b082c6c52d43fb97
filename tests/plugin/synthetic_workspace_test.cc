// The synthetic workspace of the stage benchmark is what it claims: the stock mapper (the COLMAP this
// project builds) reconstructs each walk as one model, with the cameras' true relative rotations. And the
// plugin's stages on it bridge the walks correctly or not at all.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "plugin/sfm/sparse_models.h"
#include "tests/support/synthetic_workspace.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

// 60 images in two walks of 30.
testing::SyntheticWorkspaceOptions TwoShortWalks() {
  testing::SyntheticWorkspaceOptions options;
  options.num_images = 60;
  options.num_walks = 2;
  return options;
}

TEST(SyntheticWorkspace, TheStockMapperLeavesOneModelPerWalkWithTheTrueRotations) {
  const std::filesystem::path folder = testing::ScratchFolder("synthetic_workspace");
  const testing::SyntheticWorkspace workspace = MakeSyntheticWorkspace(folder / "workspace", TwoShortWalks());
  std::filesystem::create_directories(folder / "sparse");
  const testing::CommandResult mapping =
      testing::RunCommand(testing::ColmapExtended() + " mapper --database_path " + workspace.database.string() +
                          " --image_path " + workspace.images.string() + " --output_path " +
                          (folder / "sparse").string());
  ASSERT_EQ(mapping.exit_code, 0) << mapping.output;
  const std::vector<SparseModel> models = ReadModelsOfDatabase(
      (folder / "sparse").string(), ReadDatabaseImageNames(workspace.database.string()), workspace.database.string());
  ASSERT_EQ(models.size(), 2u);
  for (const SparseModel& model : models) {
    EXPECT_EQ(model.registered_image_ids.size(), 30u) << model.path;
    EXPECT_LT(testing::WorstRotationErrorDeg(model.reconstruction, workspace), 0.2) << model.path;
  }
}

// The walls of dots are unlike anything the network was trained on, and no pair across two walks was matched
// (each image is matched with the next ones of its walk): the shipped network's priors across the walks
// claim the images overlap (optical axes a few degrees apart; the truth is about 70 deg), and nothing has
// checked that claim. The bridger must not merge on them: it refuses and says which pairs to match, or
// (should a network one day be right here) bridges within 5 deg of the truth.
TEST(SyntheticWorkspace, NetworkPriorsAcrossUnmatchedWallsBridgeCorrectlyOrNotAtAll) {
  const std::filesystem::path folder = testing::ScratchFolder("synthetic_workspace_bridging");
  const testing::SyntheticWorkspace workspace = MakeSyntheticWorkspace(folder / "workspace", TwoShortWalks());
  const std::string x = testing::ColmapExtended(), database = workspace.database.string(),
                    images = workspace.images.string(), sparse = (folder / "sparse").string(),
                    bridged = (folder / "bridged").string();
  std::filesystem::create_directories(sparse);
  for (const std::string& command :
       {x + " mapper --database_path " + database + " --image_path " + images + " --output_path " + sparse,
        x + " rotation_prior_estimator --PriorEstimation.num_threads 1 --database_path " + database +
            " --image_path " + images + " --input_path " + sparse,
        x + " model_bridger --database_path " + database + " --image_path " + images + " --input_path " + sparse +
            " --output_path " + bridged}) {
    const testing::CommandResult run = testing::RunCommand(command);
    ASSERT_EQ(run.exit_code, 0) << command << "\n" << run.output;
  }
  const nlohmann::json bridges = nlohmann::json::parse(std::ifstream(folder / "bridged" / "bridges.json"));
  ASSERT_EQ(bridges["decisions"].size(), 2u) << bridges.dump(2);
  const nlohmann::json& second = bridges["decisions"][1];
  if (second["decision"] != "bridged") {
    EXPECT_TRUE(second["decision"] == "refused" || second["decision"] == "no_evidence") << second.dump(2);
    EXPECT_NE(second["reason"].get<std::string>().find("for pairs never matched"), std::string::npos)
        << second.dump(2);
    EXPECT_FALSE(bridges["contradicted_network_priors"].empty());
    std::vector<std::string> unchecked;
    for (const auto& prior : bridges["contradicted_network_priors"]) {
      EXPECT_FALSE(prior["matched"].get<bool>());
      unchecked.push_back(prior["image1"].get<std::string>() + " " + prior["image2"].get<std::string>());
    }
    // The match list for matches_importer names the same pairs.
    EXPECT_EQ(testing::ReadDataLines(folder / "bridged" / "pairs_to_match.txt"), unchecked);
    return;
  }
  colmap::Reconstruction reconstruction;
  reconstruction.Read(bridged);
  EXPECT_EQ(reconstruction.NumRegImages(), 60u);
  EXPECT_LT(testing::WorstRotationErrorDeg(reconstruction, workspace), 5.0);
}

}  // namespace
}  // namespace colmapx
