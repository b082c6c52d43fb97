// Shards of a prior estimation run: every pair in exactly one shard, the shard folders read back as written,
// and a merge refused when a shard is missing, two runs are mixed, or a shard is damaged or short.
#include "priors/prior_shards.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

std::vector<NamedRotationPrior> PriorsOfPairs(size_t count) {
  std::vector<NamedRotationPrior> priors(count);
  for (size_t k = 0; k < count; ++k) {
    priors[k].image_name1 = "img " + std::to_string(k) + ".png";  // JSON holds names with spaces
    priors[k].image_name2 = "img " + std::to_string(k + 1) + ".png";
    priors[k].cam2_from_cam1 = Eigen::Vector4d(1.0, 0.01 * k, -0.02, 0.003 * k).normalized();
    priors[k].sigma_rad = 0.001 * (k + 1);
    priors[k].score = 0.5 * k;
    priors[k].source = "rotation_network:compact:0123";
  }
  return priors;
}

NamedImagePairs PairsOf(const std::vector<NamedRotationPrior>& priors) {
  NamedImagePairs pairs;
  for (const NamedRotationPrior& prior : priors) pairs.emplace_back(prior.image_name1, prior.image_name2);
  return pairs;
}

// Writes the shards `indices` of a run over `priors` into `folder`, as the jobs of a sharded run do.
void WriteShards(const fs::path& folder, const std::vector<NamedRotationPrior>& priors, int num_shards,
                 const std::vector<int>& indices) {
  for (int index : indices) {
    const ShardRange range = ShardOfItems(priors.size(), index, num_shards);
    const PriorShardInfo info{index, num_shards, priors.size(), PairListDigest(PairsOf(priors))};
    WritePriorShard(folder.string(), info,
                    std::vector<NamedRotationPrior>(priors.begin() + range.begin, priors.begin() + range.end));
  }
}

std::string ErrorOf(const fs::path& folder) {
  try {
    ReadPriorShards(folder.string());
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST(PriorShards, EveryItemIsInExactlyOneShardOfNearlyEqualSize) {
  for (size_t items : {0, 1, 7, 100, 1001}) {
    for (int shards : {1, 2, 3, 8, 13}) {
      size_t next = 0, smallest = items, largest = 0;
      for (int k = 0; k < shards; ++k) {
        const ShardRange range = ShardOfItems(items, k, shards);
        EXPECT_EQ(range.begin, next) << items << " items, shard " << k << " of " << shards;
        next = range.end;
        smallest = std::min(smallest, range.end - range.begin);
        largest = std::max(largest, range.end - range.begin);
      }
      EXPECT_EQ(next, items);
      EXPECT_LE(largest - smallest, 1u);
    }
  }
  EXPECT_THROW(ShardOfItems(10, 3, 3), std::invalid_argument);
  EXPECT_THROW(ShardOfItems(10, -1, 3), std::invalid_argument);
  EXPECT_THROW(ShardOfItems(10, 0, 0), std::invalid_argument);
}

TEST(PriorShards, ShardsReadBackAsOneRunInItsOrder) {
  const fs::path folder = testing::ScratchFolder("PriorShards_ReadBack");
  const std::vector<NamedRotationPrior> priors = PriorsOfPairs(10);
  WriteShards(folder, priors, 4, {2, 0, 3, 1});
  EXPECT_TRUE(HoldsPriorShards(folder.string()));
  EXPECT_FALSE(HoldsPriorShards((folder / "shard-0000-of-0004").string()));
  const std::vector<NamedRotationPrior> merged = ReadPriorShards(folder.string());
  ASSERT_EQ(merged.size(), priors.size());
  for (size_t k = 0; k < priors.size(); ++k) {
    EXPECT_EQ(merged[k].image_name1, priors[k].image_name1);
    EXPECT_EQ(merged[k].image_name2, priors[k].image_name2);
    EXPECT_LT((merged[k].cam2_from_cam1 - priors[k].cam2_from_cam1).norm(), 1e-15);
    EXPECT_NEAR(merged[k].sigma_rad, priors[k].sigma_rad, 1e-15);
    EXPECT_EQ(merged[k].score, priors[k].score);
    EXPECT_EQ(merged[k].source, priors[k].source);
  }
}

TEST(PriorShards, AnEmptyShardStillCountsAsDone) {
  const fs::path folder = testing::ScratchFolder("PriorShards_Empty");
  WriteShards(folder, PriorsOfPairs(2), 3, {0, 1, 2});  // one of the three shards has no pair
  EXPECT_EQ(ReadPriorShards(folder.string()).size(), 2u);
}

TEST(PriorShards, AMissingShardIsNamedAndNothingIsRead) {
  const fs::path folder = testing::ScratchFolder("PriorShards_Missing");
  WriteShards(folder, PriorsOfPairs(9), 3, {0, 2});
  EXPECT_NE(ErrorOf(folder).find("shard 1 of 3 is missing (shard-0001-of-0003/shard.json)"), std::string::npos)
      << ErrorOf(folder);
  // A job killed after its priors but before shard.json left an incomplete shard: still missing.
  WriteShards(folder, PriorsOfPairs(9), 3, {1});
  fs::remove(folder / "shard-0001-of-0003" / "shard.json");
  EXPECT_NE(ErrorOf(folder).find("shard 1 of 3 is missing"), std::string::npos) << ErrorOf(folder);
}

TEST(PriorShards, ShardsOfTwoRunsAreNotMixed) {
  const fs::path folder = testing::ScratchFolder("PriorShards_TwoRuns");
  WriteShards(folder, PriorsOfPairs(9), 2, {0});
  WriteShards(folder, PriorsOfPairs(8), 2, {1});  // another pair list
  EXPECT_NE(ErrorOf(folder).find("holds shards of two runs"), std::string::npos) << ErrorOf(folder);
  const fs::path counts = testing::ScratchFolder("PriorShards_TwoCounts");
  WriteShards(counts, PriorsOfPairs(9), 2, {0, 1});
  WriteShards(counts, PriorsOfPairs(9), 3, {2});  // another shard count
  EXPECT_NE(ErrorOf(counts).find("holds shards of two runs"), std::string::npos) << ErrorOf(counts);
}

TEST(PriorShards, DamagedOrShortShardsAreNamed) {
  const std::vector<NamedRotationPrior> priors = PriorsOfPairs(6);
  const auto damaged = [&](const std::string& name, const std::function<void(const fs::path&)>& damage) {
    const fs::path folder = testing::ScratchFolder("PriorShards_Damaged_" + name);
    WriteShards(folder, priors, 2, {0, 1});
    damage(folder / "shard-0001-of-0002");
    return ErrorOf(folder);
  };
  const auto rewrite = [](const fs::path& file, const std::string& contents) { std::ofstream(file) << contents; };
  EXPECT_NE(damaged("not_json", [&](const fs::path& f) { rewrite(f / "shard.json", "{\"format\": "); })
                .find("shard-0001-of-0002/shard.json: not JSON"),
            std::string::npos);
  EXPECT_NE(damaged("format", [&](const fs::path& f) { rewrite(f / "shard.json", "{\"format\": \"x\"}"); })
                .find("not a prior shard"),
            std::string::npos);
  // A shard.json whose index is `index` (JSON text), otherwise whole.
  const auto with_index = [&](const std::string& index) {
    return [&, index](const fs::path& f) {
      rewrite(f / "shard.json", R"({"format": "colmap-extended prior shard v1", "shard_index": )" + index +
                                    R"(, "num_shards": 2, "num_pairs_of_run": 6, "pairs_digest": "x"})");
    };
  };
  EXPECT_NE(damaged("index", with_index("1.5")).find("shard_index must be a count"), std::string::npos);
  EXPECT_NE(damaged("out_of_range", with_index("5")).find("shard_index must be in [0, 1]"), std::string::npos);
  EXPECT_NE(damaged("short",
                    [&](const fs::path& f) {
                      const std::vector<NamedRotationPrior> fewer(priors.begin() + 3, priors.begin() + 5);
                      rewrite(f / "rotation_priors.json",
                              WritePriorFiles(PriorFormat::kJson, fewer, 0.0).at("rotation_priors.json"));
                    })
                .find("holds 2 priors, not its 3 pairs of the run"),
            std::string::npos);
  EXPECT_NE(damaged("priors_gone", [&](const fs::path& f) { fs::remove(f / "rotation_priors.json"); })
                .find("shard-0001-of-0002"),
            std::string::npos);
  EXPECT_NE(damaged("renamed", [&](const fs::path& f) { fs::rename(f, f.parent_path() / "shard-0007-of-0002"); })
                .find("describes shard-0001-of-0002, not its folder"),
            std::string::npos);
}

}  // namespace
}  // namespace colmapx
