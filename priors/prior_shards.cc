#include "priors/prior_shards.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/file_digest.h"
#include "common/text_file.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

const char* const kShardFile = "shard.json";
const char* const kShardFormat = "colmap-extended prior shard v1";

PriorShardInfo ParseShardInfo(const fs::path& path) {
  const auto damaged = [&](const std::string& why) { return std::runtime_error(path.string() + ": " + why); };
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(ReadWholeFile(path.string()));
  } catch (const nlohmann::json::exception& error) {
    throw damaged(std::string("not JSON: ") + error.what());
  }
  if (!document.is_object() || document.value("format", "") != kShardFormat) {
    throw damaged(std::string("not a prior shard (format must be \"") + kShardFormat + "\")");
  }
  const auto count = [&](const char* key) {
    const nlohmann::json& value = document.contains(key) ? document.at(key) : nlohmann::json();
    if (!value.is_number_unsigned() || value.get<uint64_t>() > (1ull << 40)) {
      throw damaged(std::string(key) + " must be a count");
    }
    return value.get<uint64_t>();
  };
  PriorShardInfo info;
  info.shard_index = static_cast<int>(count("shard_index"));
  info.num_shards = static_cast<int>(count("num_shards"));
  info.num_pairs_of_run = count("num_pairs_of_run");
  if (!document.contains("pairs_digest") || !document.at("pairs_digest").is_string()) {
    throw damaged("pairs_digest must be a string");
  }
  info.pairs_digest = document.at("pairs_digest").get<std::string>();
  try {
    CheckShardOptions(info.shard_index, info.num_shards);
  } catch (const std::invalid_argument& error) {
    throw damaged(error.what());
  }
  return info;
}

}  // namespace

ShardRange ShardOfItems(size_t num_items, int shard_index, int num_shards) {
  CheckShardOptions(shard_index, num_shards);
  const auto boundary = [&](int k) { return num_items * static_cast<size_t>(k) / static_cast<size_t>(num_shards); };
  return {boundary(shard_index), boundary(shard_index + 1)};
}

void CheckShardOptions(int shard_index, int num_shards) {
  if (num_shards < 1 || num_shards > kMaxPriorShards) {
    throw std::invalid_argument("num_shards must be in [1, " + std::to_string(kMaxPriorShards) + "], not " +
                                std::to_string(num_shards));
  }
  if (shard_index < 0 || shard_index >= num_shards) {
    throw std::invalid_argument("shard_index must be in [0, " + std::to_string(num_shards - 1) + "], not " +
                                std::to_string(shard_index));
  }
}

std::string PairListDigest(const NamedImagePairs& pairs) {
  std::string bytes;
  for (const auto& [name1, name2] : pairs) bytes += name1 + '\0' + name2 + '\0';
  return StringDigest(bytes);
}

std::string ShardFolderName(int shard_index, int num_shards) {
  char name[32];
  std::snprintf(name, sizeof(name), "shard-%04d-of-%04d", shard_index, num_shards);
  return name;
}

std::string WritePriorShard(const std::string& runs_folder, const PriorShardInfo& info,
                            const std::vector<NamedRotationPrior>& priors) {
  CheckShardOptions(info.shard_index, info.num_shards);
  const fs::path folder = fs::path(runs_folder) / ShardFolderName(info.shard_index, info.num_shards);
  fs::create_directories(folder);
  // A re-run of the job replaces the shard; its old shard.json goes first, so that the folder never
  // claims to be complete while its priors are being replaced.
  fs::remove(folder / kShardFile);
  for (const auto& [name, contents] : WritePriorFiles(PriorFormat::kJson, priors, 0.0)) {
    WriteFileAtomically((folder / name).string(), contents);
  }
  const nlohmann::json document = {{"format", kShardFormat},
                                   {"shard_index", info.shard_index},
                                   {"num_shards", info.num_shards},
                                   {"num_pairs_of_run", info.num_pairs_of_run},
                                   {"pairs_digest", info.pairs_digest},
                                   {"num_priors", priors.size()}};
  WriteFileAtomically((folder / kShardFile).string(), document.dump(2) + "\n");
  return folder.string();
}

bool HoldsPriorShards(const std::string& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return false;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder, error)) {
    if (entry.is_directory(error) && fs::exists(entry.path() / kShardFile, error)) return true;
  }
  return false;
}

std::vector<NamedRotationPrior> ReadPriorShards(const std::string& folder) {
  std::map<int, std::pair<fs::path, PriorShardInfo>> shards;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_directory() || !fs::exists(entry.path() / kShardFile)) continue;
    const PriorShardInfo info = ParseShardInfo(entry.path() / kShardFile);
    if (entry.path().filename() != ShardFolderName(info.shard_index, info.num_shards)) {
      throw std::runtime_error((entry.path() / kShardFile).string() + ": describes " +
                               ShardFolderName(info.shard_index, info.num_shards) + ", not its folder");
    }
    if (!shards.empty()) {
      const PriorShardInfo& first = shards.begin()->second.second;
      if (info.num_shards != first.num_shards || info.pairs_digest != first.pairs_digest ||
          info.num_pairs_of_run != first.num_pairs_of_run) {
        throw std::runtime_error(folder + ": holds shards of two runs (" + shards.begin()->second.first.string() +
                                 " and " + entry.path().string() +
                                 " differ in shard count or pairs); keep one run's shards per folder");
      }
    }
    shards.emplace(info.shard_index, std::make_pair(entry.path(), info));
  }
  if (shards.empty()) throw std::runtime_error(folder + ": holds no prior shard (a folder with shard.json)");
  const int num_shards = shards.begin()->second.second.num_shards;
  for (int k = 0; k < num_shards; ++k) {
    if (!shards.count(k)) {
      throw std::runtime_error(folder + ": shard " + std::to_string(k) + " of " + std::to_string(num_shards) +
                               " is missing (" + ShardFolderName(k, num_shards) +
                               "/shard.json); re-run its job, then import again");
    }
  }
  std::vector<NamedRotationPrior> priors;
  for (const auto& [index, shard] : shards) {
    const auto& [path, info] = shard;
    std::vector<NamedRotationPrior> of_shard;
    try {
      of_shard = ReadPriorFiles(PriorFormat::kJson,
                                [&](const std::string& name) { return ReadWholeFile((path / name).string()); });
    } catch (const std::runtime_error& error) {
      throw std::runtime_error(path.string() + ": " + error.what());
    }
    const ShardRange range = ShardOfItems(info.num_pairs_of_run, index, num_shards);
    if (of_shard.size() != range.end - range.begin) {
      throw std::runtime_error(path.string() + ": holds " + std::to_string(of_shard.size()) + " priors, not its " +
                               std::to_string(range.end - range.begin) + " pairs of the run");
    }
    priors.insert(priors.end(), of_shard.begin(), of_shard.end());
  }
  return priors;
}

}  // namespace colmapx
