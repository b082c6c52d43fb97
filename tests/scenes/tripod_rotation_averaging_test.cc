// The tripod scene (pure rotation, three groups of 12 views that never overlap): stock mapper finds no
// initial pair and makes no model; rotation_averager, with the verified homography pairs inside the groups
// and test-only priors between them, recovers every rotation.
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "tests/support/ground_truth_priors.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

std::string FrameName(int index) {
  return (index < 10 ? "00" : "0") + std::to_string(index) + "_" + "ABC"[index / 12] + ".png";
}

TEST(TripodRotationAveraging, RecoversEveryRotationWhereStockMappingMakesNoModel) {
  const fs::path scene = testing::SceneFolder("tripod");
  const fs::path workspace = testing::ScratchFolder("tripod_workspace");
  const std::string database = (workspace / "database.db").string();
  const std::string images = (scene / "images").string();
  const std::string ours = testing::ColmapExtended();

  const testing::StockReconstruction stock = testing::RunStockReconstruction(scene, workspace);
  ASSERT_EQ(stock.features.exit_code, 0) << stock.features.output;
  EXPECT_TRUE(fs::is_empty(workspace / "sparse")) << "stock mapping reconstructed the tripod: " << stock.mapping.output;

  colmap::Reconstruction ground_truth;
  ground_truth.ReadText((scene / "ground_truth").string());
  std::vector<std::pair<std::string, std::string>> bridges;
  for (int group = 0; group < 3; ++group) {
    const int next = (group + 1) % 3;
    for (int a = 9; a < 12; ++a)
      for (int b = 0; b < 3; ++b) bridges.emplace_back(FrameName(12 * group + a), FrameName(12 * next + b));
  }
  testing::WriteGroundTruthPriors(database, ground_truth, bridges, testing::GroundTruthPriorOptions());

  auto run = RunCommand(ours + " rotation_averager --database_path " + database + " --output_path " +
                        (workspace / "averaged").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::cout << run.output;

  std::map<std::string, Eigen::Matrix3d> averaged;
  for (const auto& [name, rotation] : testing::ReadAveragedRotations(workspace / "averaged" / "rotations.txt")) {
    EXPECT_EQ(rotation.component, 0) << name;
    averaged[name] = rotation.cam_from_world;
  }
  ASSERT_EQ(averaged.size(), 36u);
  double within = 0.0, across = 0.0;
  for (const auto& [name1, R1] : averaged) {
    for (const auto& [name2, R2] : averaged) {
      const double error = GeodesicErrorDeg(RelativeRotation(R1, R2),
                                            RelativeRotation(ground_truth.FindImageWithName(name1)->RotationMatrix(),
                                                             ground_truth.FindImageWithName(name2)->RotationMatrix()));
      double& worst = name1[4] == name2[4] ? within : across;
      worst = std::max(worst, error);
    }
  }
  std::cout << "tripod worst relative-rotation error: within groups " << within << " deg, across " << across
            << " deg\n";
  // Inside a group: homography rotations of pure-rotation pairs with thousands of inliers (measured
  // 0.15 deg). Across: each link averages nine priors of 5 deg per axis, 5 / 3 deg per axis; 7 deg is the
  // 99.9% quantile of the angle of such an error (chi with 3 degrees of freedom: 4.03 sigma).
  EXPECT_LT(within, 0.5);
  EXPECT_LT(across, 7.0);

  // model_bridger turns it into a rotation-only model with every image, which the stock colmap reads.
  run = RunCommand(ours + " model_bridger --database_path " + database + " --image_path " + images + " --input_path " +
                   (workspace / "sparse").string() + " --output_path " + (workspace / "bridged").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  colmap::Reconstruction bridged;
  bridged.Read((workspace / "bridged").string());
  EXPECT_EQ(bridged.NumRegImages(), 36u);
  // Each group is bridged with the consensus of the same priors (bridge_rotation_consensus.h) instead of the
  // averaged rotations: the same bound against the ground truth.
  double worst_bridged = 0.0;
  for (const colmap::image_t id : bridged.RegImageIds()) {
    EXPECT_LT(bridged.Image(id).ProjectionCenter().norm(), 1e-9);
    for (const colmap::image_t other : bridged.RegImageIds()) {
      const colmap::Image &image = bridged.Image(id), &other_image = bridged.Image(other);
      worst_bridged = std::max(
          worst_bridged,
          GeodesicErrorDeg(RelativeRotation(image.RotationMatrix(), other_image.RotationMatrix()),
                           RelativeRotation(ground_truth.FindImageWithName(image.Name())->RotationMatrix(),
                                            ground_truth.FindImageWithName(other_image.Name())->RotationMatrix())));
    }
  }
  std::cout << "tripod bridged: worst relative-rotation error " << worst_bridged << " deg\n";
  EXPECT_LT(worst_bridged, 7.0);
  const auto analyzed =
      RunCommand(testing::DebianColmap() + " model_analyzer --path " + (workspace / "bridged").string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
  EXPECT_NE(analyzed.output.find("Registered images: 36"), std::string::npos) << analyzed.output;
}

}  // namespace
}  // namespace colmapx
