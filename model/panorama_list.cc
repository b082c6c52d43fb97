#include "model/panorama_list.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/comma_list.h"
#include "model/panorama_pairs.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

}  // namespace

std::string PanoramaEntry::Split() const { return split.empty() ? DatasetSplitOf(group) : split; }

bool IsSplitName(const std::string& name) { return name == "train" || name == "val" || name == "test"; }

std::vector<PanoramaEntry> ReadPanoramaCsv(const std::string& path) {
  std::ifstream stream(path);
  std::string line;
  const auto next_line = [&] {
    if (!std::getline(stream, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // Python's csv module writes CRLF
    return true;
  };
  if (!next_line()) throw std::runtime_error(path + ": empty panorama list");
  const std::vector<std::string> header = SplitCommas(line);
  const auto optional_column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto column = [&](const std::string& name) {
    const size_t k = optional_column(name);
    if (k == header.size()) throw std::runtime_error(path + ": the panorama list has no column '" + name + "'");
    return k;
  };
  const size_t id = column("panorama_id"), scene = column("scene_id"), kind = column("kind"), view = column("view"),
               file = column("file"), split = optional_column("split");
  std::vector<PanoramaEntry> entries;
  for (int number = 2; next_line(); ++number) {
    const std::vector<std::string> f = SplitCommas(line);
    const std::string where = path + ":" + std::to_string(number);
    if (f.size() != header.size()) throw std::runtime_error(where + ": wrong column count");
    int view_number = 0;
    try {
      size_t used = 0;
      view_number = std::stoi(f[view], &used);
      if (used != f[view].size()) throw std::invalid_argument(f[view]);
    } catch (const std::logic_error&) {
      throw std::runtime_error(where + ": view '" + f[view] + "' is not a number");
    }
    entries.push_back({f[id], f[scene], f[kind], (fs::path(path).parent_path() / f[file]).string(), view_number,
                       split < header.size() ? f[split] : ""});
    if (split < header.size() && !IsSplitName(f[split])) {
      throw std::runtime_error(where + ": split '" + f[split] + "' is not train, val or test");
    }
  }
  return entries;
}

std::vector<PanoramaEntry> ReadPanoramaFolder(const std::string& path) {
  std::vector<PanoramaEntry> entries;
  for (const auto& entry : fs::directory_iterator(path)) {
    const std::string extension = entry.path().extension().string();
    if (extension != ".png" && extension != ".jpg" && extension != ".jpeg" && extension != ".exr" &&
        extension != ".ktx") {
      continue;
    }
    const std::string stem = entry.path().stem().string();
    entries.push_back({stem, stem, "", entry.path().string(), 0, ""});
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return entries;
}

std::vector<std::pair<PanoramaEntry, PanoramaEntry>> PanoramaPairSources(const std::vector<PanoramaEntry>& entries,
                                                                         const std::string& split, bool translation) {
  std::map<std::string, std::vector<PanoramaEntry>> by_group;
  for (const PanoramaEntry& entry : entries) {
    if (split == "all" || entry.Split() == split) by_group[entry.group].push_back(entry);
  }
  std::vector<std::pair<PanoramaEntry, PanoramaEntry>> sources;
  for (auto& [group, members] : by_group) {
    std::sort(members.begin(), members.end(), [](const auto& a, const auto& b) { return a.view < b.view; });
    if (!translation) {
      for (const PanoramaEntry& member : members) sources.emplace_back(member, member);
    } else {
      for (size_t k = 1; k < members.size(); ++k) sources.emplace_back(members[0], members[k]);
    }
  }
  return sources;
}

double DefaultMaxPitchDeg(const std::string& kind) {
  const bool indoor = kind == "indoor" || kind == "room" || kind == "corridor" || kind == "hall";
  return indoor ? 30.0 : 45.0;
}

}  // namespace colmapx
