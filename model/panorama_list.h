// The panoramas a pair generator crops: a folder of panorama files, or a panoramas.csv as
// scripts/data/render_panoramas.py and prepare_real_panoramas.sh write it (columns panorama_id, scene_id,
// kind, view, file; optional split).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace colmapx {

struct PanoramaEntry {
  std::string id, group, kind, path;  // group: the scene (rendered) or the panorama itself
  int view = 0;                       // viewpoint number inside the group
  std::string split;                  // empty: DatasetSplitOf(group)

  std::string Split() const;
};

bool IsSplitName(const std::string& name);  // train, val or test

// Throws std::runtime_error naming the file and line of a malformed list.
std::vector<PanoramaEntry> ReadPanoramaCsv(const std::string& path);
// The PNG, JPEG, EXR and KTX files of a folder, one group each, sorted by name.
std::vector<PanoramaEntry> ReadPanoramaFolder(const std::string& path);

// The panoramas of `split` ("all": every one) as (first viewpoint, second viewpoint) sources: each
// panorama with itself, or with `translation` the first viewpoint of each group with each later one.
std::vector<std::pair<PanoramaEntry, PanoramaEntry>> PanoramaPairSources(const std::vector<PanoramaEntry>& entries,
                                                                         const std::string& split, bool translation);

// Cai et al.'s pitch range: +-30 deg for indoor kinds, +-45 deg otherwise.
double DefaultMaxPitchDeg(const std::string& kind);

}  // namespace colmapx
