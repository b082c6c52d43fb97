// model_bridger through colmap-extended on room_turn: the two stock models, joined by test-only priors
// (ground truth + 5 deg noise) between the last frames of group A and the first of group B, become one
// triangulated model with every image, which the stock Debian colmap reads. Priors that do not support
// the bridge (uninformative, or none) leave the models apart and say why; --Bridging.force merges anyway.
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/database.h"
#include "base/reconstruction.h"
#include "base/similarity_transform.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/room_turn_workspace_fixture.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

class RoomTurnBridging : public testing::RoomTurnWorkspaceTest {
 protected:
  testing::CommandResult Bridge(const fs::path& models, const std::string& extra_options = "") {
    return RunCommand(testing::ColmapExtended() + " model_bridger --database_path " + database_ + " --image_path " +
                      (scene_ / "images").string() + " --input_path " + models.string() + " --output_path " +
                      (folder_ / "bridged").string() + " " + extra_options);
  }

  nlohmann::json Bridges() const { return nlohmann::json::parse(std::ifstream(folder_ / "bridged" / "bridges.json")); }

  // The largest relative-rotation error against the ground truth over pairs with one image of each group
  // (A before the turn, B after); NaN when the bridged model lacks either group.
  double MaxAcrossBridgeErrorDeg() const {
    colmap::Reconstruction bridged;
    bridged.Read((folder_ / "bridged").string());
    double worst = std::numeric_limits<double>::quiet_NaN();
    for (const colmap::image_t a : bridged.RegImageIds()) {
      for (const colmap::image_t b : bridged.RegImageIds()) {
        const colmap::Image &image_a = bridged.Image(a), &image_b = bridged.Image(b);
        if (image_a.Name().find("_A") == std::string::npos || image_b.Name().find("_B") == std::string::npos) continue;
        const double error =
            GeodesicErrorDeg(RelativeRotation(image_a.RotationMatrix(), image_b.RotationMatrix()),
                             RelativeRotation(ground_truth_.FindImageWithName(image_a.Name())->RotationMatrix(),
                                              ground_truth_.FindImageWithName(image_b.Name())->RotationMatrix()));
        worst = std::isnan(worst) ? error : std::max(worst, error);
      }
    }
    return worst;
  }

  // Uninformative priors: "no rotation" with sigma 40 deg (what an untrained network says) on the pairs
  // across the turn.
  void WriteUninformativePriors() {
    colmap::Database database(database_);
    for (const auto& [name1, name2] : WideBridgePairs()) {
      colmap::RotationPrior prior;
      prior.qvec = Eigen::Vector4d(1, 0, 0, 0);
      prior.sigma = DegToRad(40.0);
      prior.source = "test-only:identity";
      database.WriteRotationPrior(database.ReadImageWithName(name1).ImageId(),
                                  database.ReadImageWithName(name2).ImageId(), prior);
    }
  }

  // Five frames before the turn and five after: 25 pairs.
  static std::vector<std::pair<std::string, std::string>> WideBridgePairs() {
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const char* a : {"008_A.png", "009_A.png", "010_A.png", "011_A.png", "012_A.png"})
      for (const char* b : {"013_B.png", "014_B.png", "015_B.png", "016_B.png", "017_B.png"}) pairs.emplace_back(a, b);
    return pairs;
  }
};

TEST_F(RoomTurnBridging, TwoModelsBecomeOneWithEveryImage) {
  WriteBridgePriors();
  const auto run = Bridge(SparseModels());
  ASSERT_EQ(run.exit_code, 0) << run.output;

  colmap::Reconstruction bridged;
  bridged.Read((folder_ / "bridged").string());
  ASSERT_EQ(bridged.NumRegImages(), ground_truth_.NumImages());
  EXPECT_GT(bridged.NumPoints3D(), 5000u);

  // Rotations: every pair against the ground truth (the bridge carries the averaged priors' error).
  double worst_rotation = 0.0;
  std::vector<Eigen::Vector3d> centers, true_centers;
  for (const colmap::image_t id : bridged.RegImageIds()) {
    const colmap::Image& image = bridged.Image(id);
    const colmap::Image* truth = ground_truth_.FindImageWithName(image.Name());
    centers.push_back(image.ProjectionCenter());
    true_centers.push_back(truth->ProjectionCenter());
    for (const colmap::image_t other_id : bridged.RegImageIds()) {
      const colmap::Image& other = bridged.Image(other_id);
      worst_rotation =
          std::max(worst_rotation,
                   GeodesicErrorDeg(RelativeRotation(image.RotationMatrix(), other.RotationMatrix()),
                                    RelativeRotation(truth->RotationMatrix(),
                                                     ground_truth_.FindImageWithName(other.Name())->RotationMatrix())));
    }
  }
  colmap::SimilarityTransform3 to_truth;
  ASSERT_TRUE(to_truth.Estimate(centers, true_centers));
  double sum_squared = 0.0, worst_center = 0.0;
  for (size_t k = 0; k < centers.size(); ++k) {
    Eigen::Vector3d aligned = centers[k];
    to_truth.TransformPoint(&aligned);
    const double error = (aligned - true_centers[k]).norm();
    sum_squared += error * error;
    worst_center = std::max(worst_center, error);
  }
  const double rms = std::sqrt(sum_squared / centers.size());
  std::cout << "bridged room_turn: worst relative rotation " << worst_rotation << " deg, camera centres RMS " << rms
            << " m, worst " << worst_center << " m after a similarity alignment\n";
  // Rotation: as for rotation_averager (nine 5-deg priors: 7 deg bounds the 99.9% quantile).
  EXPECT_LT(worst_rotation, 7.0);
  // Centres: the co-located bridge is exact here (B starts where A ends), so the errors come from B's
  // scale (the ratio of median scene depths, a few percent off between the groups' views) and the bridge
  // rotation error over B's 2.4 m path (2.5 deg: 0.1 m at its end). Measured: 0.018 m RMS, 0.036 m worst.
  EXPECT_LT(rms, 0.15);

  const nlohmann::json bridges = Bridges();
  EXPECT_EQ(bridges["verdict"].get<std::string>().rfind("bridged: 2 parts", 0), 0u) << bridges["verdict"];
  EXPECT_EQ(bridges["decisions"][1]["decision"], "bridged");
  EXPECT_EQ(bridges["decisions"][1]["consensus"]["pairs"], 9);
  ASSERT_EQ(bridges["placements"].size(), 2u);
  EXPECT_EQ(bridges["placements"][0]["method"], "reference");
  EXPECT_EQ(bridges["placements"][1]["method"], "co_located_bridge");
  // The turn: the last frame before it and the first after, placed side first (which of the two the mapper
  // numbered first decides which side is the reference; it has varied between runs on a loaded machine).
  const std::set<std::string> bridge_images = {bridges["placements"][1]["bridge"]["image1"].get<std::string>(),
                                               bridges["placements"][1]["bridge"]["image2"].get<std::string>()};
  EXPECT_EQ(bridge_images, (std::set<std::string>{"012_A.png", "013_B.png"}));
  EXPECT_TRUE(bridges["unbridged"].empty());

  const auto analyzed =
      RunCommand(testing::DebianColmap() + " model_analyzer --path " + (folder_ / "bridged").string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
  EXPECT_NE(analyzed.output.find("Registered images: 26"), std::string::npos) << analyzed.output;
}

TEST_F(RoomTurnBridging, NoisyPriorsWithOutliersGiveABridgeWithinThreeDegrees) {
  testing::GroundTruthPriorOptions options;
  options.outlier_ratio = 0.2;
  const int num_outliers = testing::WriteGroundTruthPriors(database_, ground_truth_, WideBridgePairs(), options);
  ASSERT_GT(num_outliers, 0);
  const auto run = Bridge(SparseModels());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json bridges = Bridges();
  ASSERT_EQ(bridges["decisions"][1]["decision"], "bridged") << bridges["decisions"].dump(2);
  const nlohmann::json& consensus = bridges["decisions"][1]["consensus"];
  EXPECT_EQ(consensus["pairs"], 25);
  EXPECT_LE(consensus["pairs"].get<int>() - consensus["inliers"].get<int>(), num_outliers + 1);
  // Both models have a Manhattan frame with up: 4 candidates, and the priors choose one decisively.
  const nlohmann::json& manhattan = bridges["decisions"][1]["manhattan"];
  ASSERT_EQ(manhattan["candidates"].size(), 4u) << manhattan.dump(2);
  EXPECT_TRUE(manhattan["decisive"].get<bool>());
  EXPECT_EQ(manhattan["status"].get<std::string>().rfind("candidate ", 0), 0u) << manhattan["status"];
  const double error = MaxAcrossBridgeErrorDeg();
  std::cout << "25 priors, " << num_outliers << " outliers: consensus sigma " << consensus["sigma_deg"]
            << " deg, bridge sigma " << bridges["decisions"][1]["sigma_deg"] << " deg, " << manhattan["status"]
            << ", worst across-bridge error " << error << " deg\n";
  EXPECT_LT(error, 3.0);
}

TEST_F(RoomTurnBridging, UninformativePriorsAreRefusedAndSayWhy) {
  WriteUninformativePriors();
  const auto run = Bridge(SparseModels());
  ASSERT_EQ(run.exit_code, 0) << run.output;  // a refusal is an answer, not a failure
  const nlohmann::json bridges = Bridges();
  const std::string verdict = bridges["verdict"];
  EXPECT_EQ(verdict.rfind("not bridged: 1 of 2 parts kept apart", 0), 0u) << verdict;
  EXPECT_NE(verdict.find("too uncertain"), std::string::npos) << verdict;
  EXPECT_NE(verdict.find("do not choose among the 4 Manhattan candidates"), std::string::npos) << verdict;
  EXPECT_NE(run.output.find(verdict), std::string::npos) << run.output;
  EXPECT_EQ(bridges["decisions"][1]["decision"], "refused");
  EXPECT_GT(bridges["decisions"][1]["consensus"]["sigma_deg"].get<double>(), 10.0);
  std::cout << "uninformative priors: " << bridges["decisions"][1]["manhattan"]["status"] << ", "
            << bridges["decisions"][1]["reason"] << "\n";
  EXPECT_FALSE(bridges["all_bridged"].get<bool>());
  ASSERT_EQ(bridges["unbridged"].size(), 1u);
  colmap::Reconstruction bridged;
  bridged.Read((folder_ / "bridged").string());
  EXPECT_EQ(bridged.NumRegImages(), 13u);  // the reference model only
  EXPECT_TRUE(std::isnan(MaxAcrossBridgeErrorDeg()));
}

// Priors too coarse for the consensus alone (sigma 12 deg over 5 images a side: 5.9 deg > 3.5) still choose
// among the 4 Manhattan candidates, and the bridge takes the candidate's rotation.
TEST_F(RoomTurnBridging, CoarsePriorsChooseAManhattanCandidate) {
  testing::GroundTruthPriorOptions options;
  options.noise_deg = options.reported_sigma_deg = 12.0;
  testing::WriteGroundTruthPriors(database_, ground_truth_, WideBridgePairs(), options);
  const auto without = Bridge(SparseModels(), "--Bridging.use_manhattan_frames 0");
  ASSERT_EQ(without.exit_code, 0) << without.output;
  EXPECT_EQ(Bridges()["decisions"][1]["decision"], "refused") << Bridges()["decisions"][1].dump(2);
  const auto run = Bridge(SparseModels());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json bridges = Bridges();
  const nlohmann::json& decision = bridges["decisions"][1];
  ASSERT_EQ(decision["decision"], "bridged") << decision.dump(2);
  EXPECT_TRUE(decision["manhattan"]["rotation_from_candidate"].get<bool>());
  EXPECT_LT(decision["sigma_deg"].get<double>(), 2.0);
  const cv::Mat picture = cv::imread((folder_ / "bridged" / "bridge_candidates.png").string());
  EXPECT_FALSE(picture.empty());
  const double error = MaxAcrossBridgeErrorDeg();
  std::cout << "25 priors of sigma 12 deg: consensus sigma " << decision["consensus"]["sigma_deg"] << " deg, "
            << decision["manhattan"]["status"] << ", bridge sigma " << decision["sigma_deg"]
            << " deg, worst across-bridge error " << error << " deg\n";
  EXPECT_LT(error, 5.0);  // the two models' frames are each 1-2 deg from the truth
}

TEST_F(RoomTurnBridging, WithoutManhattanFramesTheConsensusAloneDecides) {
  testing::GroundTruthPriorOptions options;
  options.outlier_ratio = 0.2;
  testing::WriteGroundTruthPriors(database_, ground_truth_, WideBridgePairs(), options);
  const auto run = Bridge(SparseModels(), "--Bridging.use_manhattan_frames 0");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json bridges = Bridges();
  EXPECT_TRUE(bridges["manhattan_frames"].empty());
  EXPECT_FALSE(bridges["decisions"][1].contains("manhattan"));
  EXPECT_EQ(bridges["decisions"][1]["sigma_deg"], bridges["decisions"][1]["consensus"]["sigma_deg"]);
  EXPECT_LT(MaxAcrossBridgeErrorDeg(), 3.0);
}

TEST_F(RoomTurnBridging, ForceMergesARefusedBridgeAndMarksIt) {
  WriteUninformativePriors();
  const auto run = Bridge(SparseModels(), "--Bridging.force 1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json bridges = Bridges();
  EXPECT_EQ(bridges["verdict"].get<std::string>().rfind("bridged by force", 0), 0u) << bridges["verdict"];
  EXPECT_EQ(bridges["decisions"][1]["decision"], "forced");
  EXPECT_EQ(bridges["num_images"], 26);
}

TEST_F(RoomTurnBridging, WithoutPriorsTheSecondModelStaysUnbridged) {
  const auto run = Bridge(SparseModels());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json bridges = Bridges();
  EXPECT_EQ(bridges["placements"].size(), 1u);
  EXPECT_EQ(bridges["unbridged"].size(), 1u);
  EXPECT_EQ(bridges["decisions"][1]["decision"], "no_evidence");
  EXPECT_EQ(bridges["verdict"].get<std::string>().rfind("not bridged", 0), 0u) << bridges["verdict"];
}

TEST_F(RoomTurnBridging, PriorPairsStartAtTheTurn) {
  const fs::path pairs = folder_ / "pairs.txt";
  const auto run = RunCommand(testing::ColmapExtended() + " prior_pair_selector --database_path " + database_ +
                              " --input_path " + SparseModels().string() + " --output_path " + pairs.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<std::string> lines = testing::ReadDataLines(pairs);
  ASSERT_EQ(lines.size(), 10u);                     // max_pairs_per_component_pair between the two models
  // The last frame before the turn and the first after, in the order of the models the mapper numbered.
  EXPECT_TRUE(lines.front() == "012_A.png 013_B.png" || lines.front() == "013_B.png 012_A.png") << lines.front();
  for (const std::string& pair : lines) {           // every pair joins the two models
    EXPECT_NE(pair.find("_A.png"), std::string::npos) << pair;
    EXPECT_NE(pair.find("_B.png"), std::string::npos) << pair;
  }
}

TEST_F(RoomTurnBridging, ModelOfAnotherDatabaseFailsAndWritesNothing) {
  testing::WriteTextModelWithoutPoints(folder_ / "foreign" / "0", {{1, "not_in_this_database.png"}});
  const auto run = Bridge(folder_ / "foreign");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("belongs to another database"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(folder_ / "bridged"));
  EXPECT_FALSE(fs::exists(folder_ / "bridged.tmp"));
}

}  // namespace
}  // namespace colmapx
