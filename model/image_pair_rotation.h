// The relative rotation of two images of any size, as the rotation_estimator command reports it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace colmapx {

struct ImagePairRotationOptions {
  std::string weights;         // empty: the shipped weights
  double focal_length1 = 0.0;  // pixels; 0: unknown (the central square is taken as the network's FoV)
  double focal_length2 = 0.0;
  int num_threads = 2;  // LibTorch threads; <= 0: all
  // > 0: the estimate moved onto the two crops' Manhattan frames when within this many of its sigmas
  // (RotationEstimator::EnableManhattanSnap); the network's estimate is reported beside it.
  double manhattan_snap_max_sigmas = 0.0;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

// cam2_from_cam1 (COLMAP camera axes) as quaternion, matrix and yaw/pitch/roll, its angle, sigma, the
// forward/backward disagreement and the weights' id (with the Manhattan snap: whether it moved the estimate,
// and the network's quaternion); written as JSON to `output_path` unless it is empty.
// Throws std::invalid_argument for an output that is one of the inputs (before any work),
// std::runtime_error naming a bad file.
nlohmann::json EstimateImagePairRotation(const std::string& image_path1, const std::string& image_path2,
                                         const std::string& output_path, const ImagePairRotationOptions& options);

}  // namespace colmapx
