#include "model/panorama_pair_generation.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/option_checks.h"
#include "model/image_io.h"
#include "model/pair_manifest.h"
#include "model/panorama_crops.h"
#include "model/panorama_list.h"
#include "model/panorama_pairs.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

using PanoramaSource = std::pair<PanoramaEntry, PanoramaEntry>;

// The pairs of one source: its share s, s + S, s + 2S, ... of each class's count.
void CropPairsOfSource(const PanoramaSource& source, size_t source_index, size_t num_sources,
                       const PanoramaPairOptions& options, const std::string& folder, std::vector<PairRecord>* pairs) {
  const auto& [first, second] = source;
  const cv::Mat panorama1 = ReadPanorama(first.path);
  const cv::Mat panorama2 = options.translation ? ReadPanorama(second.path) : panorama1;
  std::mt19937_64 rng(PanoramaSeed(options.seed, second.id));
  const double pitch = options.max_pitch_deg > 0.0 ? options.max_pitch_deg : DefaultMaxPitchDeg(first.kind);
  const int total = options.num_large + options.num_small + options.num_none;
  const std::vector<std::pair<OverlapClass, int>> wanted = {{OverlapClass::kLarge, options.num_large},
                                                            {OverlapClass::kSmall, options.num_small},
                                                            {OverlapClass::kNone, options.num_none}};
  for (const auto& [overlap, count] : wanted) {
    for (int k = static_cast<int>(source_index); k < count; k += static_cast<int>(num_sources)) {
      PairRecord pair;
      std::tie(pair.view1, pair.view2) = SampleViewPair(overlap, pitch, rng);
      pair.pair_id = std::string(OverlapClassName(overlap)) + "_" + std::to_string(k);
      pair.panorama_id = first.id;
      pair.panorama_id2 = second.id;
      pair.image1 = "images/" + pair.pair_id + "_1.png";
      pair.image2 = "images/" + pair.pair_id + "_2.png";
      pair.cam2_from_cam1 = CropPairRotation(pair.view1, pair.view2);
      pair.overlap = overlap;
      const fs::path root(folder);
      WritePngAtomically((root / pair.image1).string(),
                         RenderPerspectiveCrop(panorama1, pair.view1, options.image_size, options.fov_deg));
      WritePngAtomically((root / pair.image2).string(),
                         RenderPerspectiveCrop(panorama2, pair.view2, options.image_size, options.fov_deg));
      pairs->push_back(std::move(pair));
      if (pairs->size() % 500 == 0) {
        std::cout << "[panorama_pair_generator] " << pairs->size() << "/" << total << " pairs" << std::endl;
      }
    }
  }
}

// By class, then by the number in the pair id.
void SortPairs(std::vector<PairRecord>* pairs) {
  const auto key = [](const PairRecord& pair) {
    return std::make_pair(pair.overlap, std::stoi(pair.pair_id.substr(pair.pair_id.find('_') + 1)));
  };
  std::sort(pairs->begin(), pairs->end(), [&](const PairRecord& a, const PairRecord& b) { return key(a) < key(b); });
}

std::string SettingsLine(const std::string& input_path, size_t num_sources, const PanoramaPairOptions& options) {
  std::ostringstream settings;
  settings << "panorama_pair_generator input=" << fs::path(input_path).filename().string() << " split=" << options.split
           << " seed=" << options.seed << " image_size=" << options.image_size << " fov_deg=" << options.fov_deg
           << " max_pitch_deg=" << options.max_pitch_deg << " translation=" << options.translation
           << " panoramas=" << num_sources;
  return settings.str();
}

}  // namespace

void PanoramaPairOptions::Check() const {
  if (split != "all" && !IsSplitName(split)) {
    throw std::invalid_argument("--split must be train, val, test or all, not '" + split + "'");
  }
  if (image_size < 16) ThrowInvalidOption("image_size", ">= 16", image_size);
  if (!(fov_deg > 0.0 && fov_deg < 180.0)) ThrowInvalidOption("fov_deg", "in (0, 180)", fov_deg);
  if (!(max_pitch_deg < 90.0)) ThrowInvalidOption("max_pitch_deg", "< 90 (or < 0 for the default)", max_pitch_deg);
  CheckOptionNonNegative("num_large", num_large);
  CheckOptionNonNegative("num_small", num_small);
  CheckOptionNonNegative("num_none", num_none);
}

PanoramaPairSummary GeneratePanoramaPairs(const std::string& input_path, const std::string& output_path,
                                          const PanoramaPairOptions& options) {
  if (!fs::exists(input_path)) throw std::runtime_error(input_path + ": no such file or folder");
  if (fs::exists(output_path) && !fs::exists(fs::path(output_path) / "pairs.csv")) {
    throw std::runtime_error(output_path + ": exists and is not a pair folder (no pairs.csv); not overwriting it");
  }
  const std::vector<PanoramaSource> sources =
      PanoramaPairSources(fs::is_directory(input_path) ? ReadPanoramaFolder(input_path) : ReadPanoramaCsv(input_path),
                          options.split, options.translation);
  if (sources.empty()) {
    throw std::runtime_error(input_path + ": no panoramas" + (options.translation ? " with a second viewpoint" : "") +
                             " in split '" + options.split + "'");
  }
  std::vector<PairRecord> pairs;
  const std::string staging = TemporaryPathBeside(output_path);
  fs::remove_all(staging);
  try {
    fs::create_directories(fs::path(staging) / "images");
    for (size_t s = 0; s < sources.size(); ++s)
      CropPairsOfSource(sources[s], s, sources.size(), options, staging, &pairs);
    SortPairs(&pairs);
    WriteFileAtomically((fs::path(staging) / "pairs.csv").string(),
                        PairManifestText(pairs, {SettingsLine(input_path, sources.size(), options)}));
    fs::remove_all(output_path);  // an earlier pair folder (checked above)
    fs::rename(staging, output_path);
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
  return {pairs.size(), sources.size(), (fs::path(output_path) / "pairs.csv").string()};
}

}  // namespace colmapx
