// The panorama_pair_generator command's job: equirectangular panoramas -> perspective crop pairs with
// ground truth, per overlap class, written as OUTPUT/images/ and OUTPUT/pairs.csv (model/pair_manifest.h)
// beside the output and then renamed over it.
#pragma once

#include <string>

#include "model/network_input.h"

namespace colmapx {

struct PanoramaPairOptions {
  // train, val, test or all: the list's split column where it has one, else by scene (folder: by
  // panorama) as model/panorama_pairs.h hashes it.
  std::string split = "all";
  int num_large = 100;  // pairs per overlap class, spread over the panoramas
  int num_small = 100;
  int num_none = 100;
  int image_size = 128;             // crop side, pixels
  double fov_deg = kNetworkFovDeg;  // crop field of view, degrees
  double max_pitch_deg = -1.0;      // < 0: DefaultMaxPitchDeg of each panorama's kind
  bool translation = false;         // pairs of two viewpoints of a scene (the -T variant)
  int seed = 1;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct PanoramaPairSummary {
  size_t num_pairs = 0;
  size_t num_panorama_sources = 0;
  std::string manifest_path;
};

// `input_path`: a folder of panoramas (PNG, JPEG, EXR, KTX cube maps) or a panoramas.csv. Refuses an
// existing output that is not a pair folder. Throws std::runtime_error naming a bad file.
PanoramaPairSummary GeneratePanoramaPairs(const std::string& input_path, const std::string& output_path,
                                          const PanoramaPairOptions& options);

}  // namespace colmapx
