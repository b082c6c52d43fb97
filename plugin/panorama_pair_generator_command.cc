// panorama_pair_generator: equirectangular panoramas -> perspective crop pairs with ground truth.
//   --input_path    a folder of panoramas (PNG, JPEG, EXR, KTX cube maps), or a panoramas.csv as
//                   scripts/data/render_panoramas.py and prepare_real_panoramas.sh write (columns
//                   panorama_id, scene_id, kind, view, file; optional split)
//   --output_path   gets images/ and pairs.csv (model/pair_manifest.h); written beside, then renamed
//   --split         train, val, test or all: the list's split column where it has one, else by scene
//                   (folder: by panorama) as model/panorama_pairs.h hashes it
//   --num_large/--num_small/--num_none   pairs per overlap class, spread over the panoramas
//   --translation 1 the -T variant: crop 1 from viewpoint 0 of a scene, crop 2 from another viewpoint
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

#include "model/image_io.h"
#include "model/pair_manifest.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct PanoramaEntry {
  std::string id, group, kind, path;
  int view = 0;
  std::string split;  // empty: DatasetSplitOf(group)

  std::string Split() const { return split.empty() ? DatasetSplitOf(group) : split; }
};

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
  std::vector<std::string> header;
  std::stringstream header_stream(line);
  for (std::string field; std::getline(header_stream, field, ',');) header.push_back(field);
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
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) f.push_back(field);
    if (f.size() != header.size()) throw std::runtime_error(path + ":" + std::to_string(number) + ": wrong column count");
    entries.push_back({f[id], f[scene], f[kind], (fs::path(path).parent_path() / f[file]).string(), std::stoi(f[view]),
                       split < header.size() ? f[split] : ""});
    if (split < header.size() && !IsSplitName(f[split])) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": split '" + f[split] +
                               "' is not train, val or test");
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

double DefaultMaxPitchDeg(const std::string& kind) {
  const bool indoor = kind == "indoor" || kind == "room" || kind == "corridor" || kind == "hall";
  return indoor ? 30.0 : 45.0;  // Cai et al.: indoor +-30, outdoor +-45
}

}  // namespace

int RunPanoramaPairGenerator(int argc, char** argv) {
  std::string input_path, output_path, split = "all";
  int num_large = 100, num_small = 100, num_none = 100, image_size = 128, seed = 1;
  double fov_deg = 90.0, max_pitch_deg = -1.0;
  bool translation = false;
  colmap::OptionManager options;
  options.AddRequiredOption("input_path", &input_path, "folder of panoramas or a panoramas.csv");
  options.AddRequiredOption("output_path", &output_path);
  options.AddDefaultOption("split", &split, "train, val, test or all");
  options.AddDefaultOption("num_large", &num_large);
  options.AddDefaultOption("num_small", &num_small);
  options.AddDefaultOption("num_none", &num_none);
  options.AddDefaultOption("image_size", &image_size);
  options.AddDefaultOption("fov_deg", &fov_deg);
  options.AddDefaultOption("max_pitch_deg", &max_pitch_deg, "-1: 30 for indoor kinds, else 45");
  options.AddDefaultOption("translation", &translation, "pairs of two viewpoints of a scene (-T variant)");
  options.AddDefaultOption("seed", &seed);
  options.Parse(argc, argv);

  const fs::path partial = output_path + ".partial";
  try {
    if (split != "all" && !IsSplitName(split)) {
      throw std::invalid_argument("--split must be train, val, test or all, not '" + split + "'");
    }
    if (image_size < 16 || fov_deg <= 0.0 || fov_deg >= 180.0 || num_large < 0 || num_small < 0 || num_none < 0) {
      throw std::invalid_argument("need image_size >= 16, 0 < fov_deg < 180 and non-negative pair counts");
    }
    if (!fs::exists(input_path)) throw std::runtime_error(input_path + ": no such file or folder");
    if (fs::exists(output_path) && !fs::exists(fs::path(output_path) / "pairs.csv")) {
      throw std::runtime_error(output_path + ": exists and is not a pair folder (no pairs.csv); not overwriting it");
    }
    std::vector<PanoramaEntry> all =
        fs::is_directory(input_path) ? ReadPanoramaFolder(input_path) : ReadPanoramaCsv(input_path);
    // (first viewpoint, second viewpoint or itself) per panorama group member.
    std::vector<std::pair<PanoramaEntry, PanoramaEntry>> sources;
    std::map<std::string, std::vector<PanoramaEntry>> by_group;
    for (const PanoramaEntry& entry : all) {
      if (split == "all" || entry.Split() == split) by_group[entry.group].push_back(entry);
    }
    for (auto& [group, members] : by_group) {
      std::sort(members.begin(), members.end(), [](const auto& a, const auto& b) { return a.view < b.view; });
      if (!translation) {
        for (const PanoramaEntry& member : members) sources.emplace_back(member, member);
      } else {
        for (size_t k = 1; k < members.size(); ++k) sources.emplace_back(members[0], members[k]);
      }
    }
    if (sources.empty()) {
      throw std::runtime_error(input_path + ": no panoramas" + (translation ? " with a second viewpoint" : "") +
                               " in split '" + split + "'");
    }
    fs::remove_all(partial);
    fs::create_directories(partial / "images");
    std::vector<PairRecord> pairs;
    const int total = num_large + num_small + num_none;
    const std::vector<std::pair<OverlapClass, int>> wanted = {
        {OverlapClass::kLarge, num_large}, {OverlapClass::kSmall, num_small}, {OverlapClass::kNone, num_none}};
    for (size_t s = 0; s < sources.size(); ++s) {
      const auto& [first, second] = sources[s];
      const cv::Mat panorama1 = ReadPanorama(first.path);
      const cv::Mat panorama2 = translation ? ReadPanorama(second.path) : panorama1;
      std::mt19937_64 rng(PanoramaSeed(seed, second.id));
      const double pitch = max_pitch_deg > 0.0 ? max_pitch_deg : DefaultMaxPitchDeg(first.kind);
      for (const auto& [overlap, count] : wanted) {
        // This source's share of the class: pairs s, s + S, s + 2S, ... of the class.
        for (int k = static_cast<int>(s); k < count; k += static_cast<int>(sources.size())) {
          PairRecord pair;
          std::tie(pair.view1, pair.view2) = SampleViewPair(overlap, pitch, rng);
          pair.pair_id = std::string(OverlapClassName(overlap)) + "_" + std::to_string(k);
          pair.panorama_id = first.id;
          pair.panorama_id2 = second.id;
          pair.image1 = "images/" + pair.pair_id + "_1.png";
          pair.image2 = "images/" + pair.pair_id + "_2.png";
          pair.cam2_from_cam1 = CropPairRotation(pair.view1, pair.view2);
          pair.overlap = overlap;
          WritePngAtomically((partial / pair.image1).string(), RenderPerspectiveCrop(panorama1, pair.view1, image_size, fov_deg));
          WritePngAtomically((partial / pair.image2).string(), RenderPerspectiveCrop(panorama2, pair.view2, image_size, fov_deg));
          pairs.push_back(std::move(pair));
          if (pairs.size() % 500 == 0) {
            std::cout << "[panorama_pair_generator] " << pairs.size() << "/" << total << " pairs" << std::endl;
          }
        }
      }
    }
    std::sort(pairs.begin(), pairs.end(), [](const PairRecord& a, const PairRecord& b) {
      return std::make_pair(a.overlap, std::stoi(a.pair_id.substr(a.pair_id.find('_') + 1))) <
             std::make_pair(b.overlap, std::stoi(b.pair_id.substr(b.pair_id.find('_') + 1)));
    });
    std::ostringstream settings;
    settings << "panorama_pair_generator input=" << fs::path(input_path).filename().string() << " split=" << split
             << " seed=" << seed << " image_size=" << image_size << " fov_deg=" << fov_deg
             << " max_pitch_deg=" << max_pitch_deg << " translation=" << translation << " panoramas=" << sources.size();
    WriteFileAtomically((partial / "pairs.csv").string(), PairManifestText(pairs, {settings.str()}));
    fs::remove_all(output_path);
    fs::rename(partial, output_path);
    std::cout << "[panorama_pair_generator] " << pairs.size() << " pairs from " << sources.size()
              << " panoramas -> " << (fs::path(output_path) / "pairs.csv").string() << std::endl;
  } catch (const std::exception& error) {
    fs::remove_all(partial);
    std::cerr << "ERROR: panorama_pair_generator: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
