// rotation_averager through colmap-extended on room_turn: stock mapping leaves two models (group A, group
// B) with no verified pair between them; priors between the groups (test-only, from the ground truth with
// 5 deg noise) let rotation averaging put every image into one rotation frame.
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "base/database.h"
#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "tests/support/room_turn_workspace_fixture.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

class RoomTurnRotationAveraging : public testing::RoomTurnWorkspaceTest {
 protected:
  std::map<std::string, testing::AveragedRotation> Average(const std::string& extra_options = "") {
    const auto run =
        RunCommand(testing::ColmapExtended() + " rotation_averager --database_path " + database_ + " --input_path " +
                   SparseModels().string() + " --output_path " + (folder_ / "averaged").string() + extra_options);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    std::cout << run.output;
    return testing::ReadAveragedRotations(folder_ / "averaged" / "rotations.txt");
  }
};

TEST_F(RoomTurnRotationAveraging, PriorsBetweenTheModelsGiveOneRotationFrame) {
  WriteBridgePriors();
  const auto rotations = Average();
  ASSERT_EQ(rotations.size(), ground_truth_.NumImages());
  double within = 0.0, across = 0.0;
  for (const auto& [name1, r1] : rotations) {
    EXPECT_EQ(r1.component, 0) << name1;
    for (const auto& [name2, r2] : rotations) {
      const double error = GeodesicErrorDeg(RelativeRotation(r1.cam_from_world, r2.cam_from_world),
                                            RelativeRotation(ground_truth_.FindImageWithName(name1)->RotationMatrix(),
                                                             ground_truth_.FindImageWithName(name2)->RotationMatrix()));
      double& worst = name1[4] == name2[4] ? within : across;
      worst = std::max(worst, error);
    }
  }
  // Within a group the models' own rotations hold: measured 0.13-0.44 deg, as the stock reconstruction
  // (multi-threaded, not the same from run to run) and the two-view edges that pull on it vary; a broken
  // averaging is degrees off. Across: nine priors of 5 deg per axis average to 5 / 3 deg per axis; 7 deg
  // is the 99.9% quantile of the angle of such an error (chi with 3 degrees of freedom: 4.03 sigma).
  // Measured: 2.5 deg.
  EXPECT_LT(within, 1.0);
  EXPECT_LT(across, 7.0);
  std::cout << "worst relative-rotation error: within groups " << within << " deg, across " << across << " deg\n";

  // The per-edge report names every edge with its source.
  std::ifstream edges(folder_ / "averaged" / "edges.csv");
  std::string header, line;
  std::getline(edges, header);
  EXPECT_EQ(header, "image_id1,image_id2,name1,name2,source,sigma_deg,num_inliers,residual_deg,inlier");
  int priors = 0;
  while (std::getline(edges, line)) priors += line.find(",rotation_prior,") != std::string::npos;
  EXPECT_EQ(priors, 9);
}

TEST_F(RoomTurnRotationAveraging, WithoutPriorsTheModelsStayApart) {
  const auto rotations = Average();
  std::set<int> components;
  for (const auto& [name, rotation] : rotations) components.insert(rotation.component);
  EXPECT_GE(components.size(), 2u);
}

TEST_F(RoomTurnRotationAveraging, OutlierPriorsAreRejected) {
  WriteBridgePriors();
  testing::GroundTruthPriorOptions options;
  // Two more priors that are plainly wrong (random rotations).
  options.outlier_ratio = 1.0;
  options.seed = 7;
  const int outliers = testing::WriteGroundTruthPriors(
      database_, ground_truth_, {{"009_A.png", "016_B.png"}, {"008_A.png", "017_B.png"}}, options);
  ASSERT_EQ(outliers, 2);
  Average();
  std::ifstream edges(folder_ / "averaged" / "edges.csv");
  std::string line;
  int rejected_priors = 0, kept_priors = 0;
  while (std::getline(edges, line)) {
    if (line.find(",rotation_prior,") == std::string::npos) continue;
    const bool wrong =
        line.find("009_A.png,016_B.png") != std::string::npos || line.find("008_A.png,017_B.png") != std::string::npos;
    const bool inlier = line.back() == '1';
    if (wrong)
      rejected_priors += !inlier;
    else
      kept_priors += inlier;
  }
  EXPECT_EQ(rejected_priors, 2);
  EXPECT_EQ(kept_priors, 9);
}

TEST_F(RoomTurnRotationAveraging, InfinitePriorFailsAndWritesNothing) {
  {
    colmap::Database database(database_);
    colmap::RotationPrior prior;
    prior.qvec = Eigen::Vector4d(INFINITY, 0, 0, 0);  // SQLite stores NaN as NULL, which the table rejects
    prior.source = "test";
    database.WriteRotationPrior(1, 2, prior);
  }
  const auto run = RunCommand(testing::ColmapExtended() + " rotation_averager --database_path " + database_ +
                              " --output_path " + (folder_ / "averaged").string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("is not finite"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find(database_), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(folder_ / "averaged"));
}

}  // namespace
}  // namespace colmapx
