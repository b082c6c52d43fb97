// rotation_prior_estimator through colmap-extended on the room_turn workspace with the real network: it
// writes one prior per selected pair with the weights' id as source, re-running leaves the table the same,
// each pair is estimated once whatever the list repeats, priors of other sources are kept, and a pair
// list naming an unknown image fails without writing anything.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "model/rotation_weights.h"
#include "tests/support/room_turn_workspace_fixture.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

class RoomTurnPriorEstimation : public testing::RoomTurnWorkspaceTest {
 protected:
  // An untrained compact network: the real inference path, independent of the shipped weights.
  std::string Weights() {
    const std::string path = (folder_ / "compact.pt").string();
    if (!fs::exists(path)) {
      torch::manual_seed(8);
      RotationNetwork network(RotationNetworkConfig::Compact());
      SaveRotationWeights(network, path, {{"training_command", "untrained, for tests"}});
    }
    return path;
  }
  testing::CommandResult Estimate(const std::string& extra) { return EstimateInto(database_, extra); }
  testing::CommandResult EstimateInto(const std::string& database, const std::string& extra) {
    return RunCommand(testing::ColmapExtended() + " rotation_prior_estimator --database_path " + database +
                      " --image_path " + (scene_ / "images").string() + " --weights " + Weights() + " " + extra);
  }
  std::vector<colmap::RotationPrior> Priors() { return PriorsOf(database_); }
  static std::vector<colmap::RotationPrior> PriorsOf(const std::string& path) {
    colmap::Database database(path);
    std::vector<colmap::image_pair_t> ids;
    std::vector<colmap::RotationPrior> priors;
    database.ReadAllRotationPriors(&ids, &priors);
    return priors;
  }
};

TEST_F(RoomTurnPriorEstimation, WritesOnePriorPerSelectedPairAndIsIdempotent) {
  const auto run = Estimate("--input_path " + SparseModels().string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<colmap::RotationPrior> first = Priors();
  ASSERT_GE(first.size(), 5u);
  // The source names the weights file, and the overlap specialist its sidecar names.
  std::string source = "rotation_network:compact:" + FileDigest(Weights());
  const WeightsSidecar sidecar = ReadWeightsSidecar(SidecarPath(Weights()));
  if (sidecar.overlap_specialist) {
    source += "+overlap:compact:" + FileDigest(OverlapSpecialistPath(Weights(), *sidecar.overlap_specialist));
  }
  for (const colmap::RotationPrior& prior : first) {
    EXPECT_EQ(prior.source, source);
    EXPECT_NEAR(prior.qvec.norm(), 1.0, 1e-9);
    EXPECT_GT(prior.sigma, 0.0);
  }
  ASSERT_EQ(Estimate("--input_path " + SparseModels().string()).exit_code, 0);
  const std::vector<colmap::RotationPrior> second = Priors();
  ASSERT_EQ(second.size(), first.size());
  for (size_t k = 0; k < first.size(); ++k) {
    EXPECT_TRUE(first[k].qvec.isApprox(second[k].qvec, 1e-6));
    EXPECT_NEAR(first[k].sigma, second[k].sigma, 1e-9);
  }
}

TEST_F(RoomTurnPriorEstimation, UnknownImageInThePairListWritesNothing) {
  const std::string pairs = (folder_ / "pairs.txt").string();
  std::ofstream(pairs) << "010_A.png 013_B.png\n010_A.png no_such_image.png\n";
  const auto run = Estimate("--pairs_path " + pairs);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("no_such_image.png is not in"), std::string::npos) << run.output;
  EXPECT_TRUE(Priors().empty());
}

TEST_F(RoomTurnPriorEstimation, EachPairOnceInEitherOrder) {
  const std::string pairs = (folder_ / "pairs.txt").string();
  std::ofstream(pairs) << "010_A.png 013_B.png\n013_B.png 010_A.png\n010_A.png 013_B.png\n011_A.png 013_B.png\n";
  const auto run = Estimate("--pairs_path " + pairs);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_EQ(Priors().size(), 2u);
  EXPECT_NE(run.output.find("estimated once: 2"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Wrote 2 rotation priors"), std::string::npos) << run.output;
}

// A surveyed prior is more trusted than the network's guess: kept unless --PriorEstimation.overwrite 1.
TEST_F(RoomTurnPriorEstimation, PriorsOfOtherSourcesAreKeptUnlessOverwriteIsAsked) {
  colmap::RotationPrior surveyed;
  surveyed.qvec = Eigen::Vector4d(0.5, 0.0, 0.8660254037844386, 0.0);
  surveyed.sigma = 0.5 * M_PI / 180.0;
  surveyed.source = "surveyed_ground_truth";
  colmap::image_t id1, id2;
  {
    colmap::Database database(database_);
    id1 = database.ReadImageWithName("012_A.png").ImageId();
    id2 = database.ReadImageWithName("013_B.png").ImageId();
    database.WriteRotationPrior(id1, id2, surveyed);
  }
  const std::string pairs = (folder_ / "pairs.txt").string();
  std::ofstream(pairs) << "012_A.png 013_B.png\n011_A.png 013_B.png\n";
  const auto run = Estimate("--pairs_path " + pairs);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("was kept"), std::string::npos) << run.output;
  EXPECT_EQ(colmap::Database(database_).ReadRotationPrior(id1, id2).source, "surveyed_ground_truth");
  EXPECT_EQ(Priors().size(), 2u);

  ASSERT_EQ(Estimate("--pairs_path " + pairs + " --PriorEstimation.overwrite 1").exit_code, 0);
  EXPECT_EQ(colmap::Database(database_).ReadRotationPrior(id1, id2).source.rfind("rotation_network:", 0), 0u);
}

// Three jobs of a sharded run write shard folders and leave the database alone; the importer refuses the
// merge while a shard is missing, then writes exactly the single-process run's priors.
TEST_F(RoomTurnPriorEstimation, ShardsMergedByTheImporterEqualTheSingleProcessRun) {
  const std::string models = " --input_path " + SparseModels().string();
  ASSERT_EQ(Estimate(models).exit_code, 0);
  const std::vector<colmap::RotationPrior> single = Priors();
  ASSERT_GE(single.size(), 5u);

  const std::string sharded = (folder_ / "sharded.db").string();
  fs::copy_file(testing::RoomTurnWorkspace() / "database.db", sharded);
  const std::string shards = (folder_ / "shards").string();
  const auto shard = [&](int k) {
    return EstimateInto(sharded, models + " --PriorEstimation.num_shards 3 --PriorEstimation.shard_index " +
                                     std::to_string(k) + " --PriorEstimation.output_path " + shards);
  };
  const auto import = [&] {
    return RunCommand(testing::ColmapExtended() + " rotation_prior_importer --database_path " + sharded +
                      " --input_path " + shards);
  };
  for (int k : {0, 2}) {
    const auto run = shard(k);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_NE(run.output.find("of shard " + std::to_string(k) + " of 3 (" + std::to_string(single.size()) +
                              " pairs in the run)"),
              std::string::npos)
        << run.output;
  }
  EXPECT_TRUE(PriorsOf(sharded).empty());
  const auto refused = import();
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("shard 1 of 3 is missing"), std::string::npos) << refused.output;
  EXPECT_TRUE(PriorsOf(sharded).empty());

  ASSERT_EQ(shard(1).exit_code, 0);
  const auto merged_run = import();
  ASSERT_EQ(merged_run.exit_code, 0) << merged_run.output;
  EXPECT_NE(merged_run.output.find("Imported " + std::to_string(single.size())), std::string::npos)
      << merged_run.output;
  const std::vector<colmap::RotationPrior> merged = PriorsOf(sharded);
  ASSERT_EQ(merged.size(), single.size());
  // Float32 inference is not bit-reproducible from run to run: with the same inputs one pair's estimate
  // has differed by 0.0017 deg between two runs of the Slurm test. 1e-4 is 0.011 deg; a merge that mixed
  // up pairs or shards would be degrees off.
  for (size_t k = 0; k < single.size(); ++k) {  // both tables in pair-id order
    EXPECT_LT(SignInvariantQuaternionDistance(merged[k].qvec, single[k].qvec), 1e-4) << k;
    EXPECT_NEAR(merged[k].sigma, single[k].sigma, 1e-2 * single[k].sigma) << k;
    EXPECT_NEAR(merged[k].score, single[k].score, 1e-3) << k;
    EXPECT_EQ(merged[k].source, single[k].source);
  }
}

TEST_F(RoomTurnPriorEstimation, ManyShardsNeedAnOutputFolder) {
  const auto run = Estimate("--input_path " + SparseModels().string() + " --PriorEstimation.num_shards 2");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--PriorEstimation.num_shards > 1 needs --PriorEstimation.output_path"), std::string::npos)
      << run.output;
  EXPECT_TRUE(Priors().empty());
}

}  // namespace
}  // namespace colmapx
