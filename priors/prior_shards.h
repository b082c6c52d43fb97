// Prior estimation split over independent jobs (a Slurm job array, a Kubernetes Indexed Job): the pairs of
// one run are cut into contiguous shards; each job writes its shard's priors into a folder of its own,
// "shard-KKKK-of-NNNN" (the json exchange format of prior_formats.h plus shard.json, written last), and the
// importer merges the folders of one run after checking that every shard is there once and that all were
// cut from the same pairs.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "priors/prior_formats.h"

namespace colmapx {

using NamedImagePairs = std::vector<std::pair<std::string, std::string>>;

struct ShardRange {
  size_t begin = 0;
  size_t end = 0;
};

// The items [begin, end) of shard `shard_index` of `num_shards` near-equal contiguous shards (contiguous:
// the pairs of one image stay together, so a job embeds fewer images). Requires 0 <= shard_index < num_shards.
ShardRange ShardOfItems(size_t num_items, int shard_index, int num_shards);

// Folder names hold four digits of shard index and count.
inline constexpr int kMaxPriorShards = 9999;

// Throws std::invalid_argument naming the options when the shard is not one of num_shards in
// [1, kMaxPriorShards].
void CheckShardOptions(int shard_index, int num_shards);

struct PriorShardInfo {
  int shard_index = 0;
  int num_shards = 1;
  size_t num_pairs_of_run = 0;  // the whole run's pairs, every shard together
  std::string pairs_digest;     // of the whole run's pair list: the same in every shard of one run
};

// A digest of the pair list, in its order.
std::string PairListDigest(const NamedImagePairs& pairs);

// "shard-0003-of-0008".
std::string ShardFolderName(int shard_index, int num_shards);

// Writes the shard's folder `ShardFolderName(...)` inside `runs_folder` (created): the priors first, then
// shard.json, each through a temporary, so that a folder with shard.json is complete. Returns its path.
std::string WritePriorShard(const std::string& runs_folder, const PriorShardInfo& info,
                            const std::vector<NamedRotationPrior>& priors);

// True when `folder` holds shard folders (a sub-folder with shard.json) rather than one export.
bool HoldsPriorShards(const std::string& folder);

// Every prior of the shards in `folder`, shard by shard. Throws std::runtime_error naming the folder and
// the problem: a shard missing (which one, so that its job can be re-run), two runs mixed (different
// shard counts or pair lists), a damaged shard.json, a shard whose prior count is not its share of the run.
std::vector<NamedRotationPrior> ReadPriorShards(const std::string& folder);

}  // namespace colmapx
