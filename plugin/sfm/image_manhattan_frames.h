// The Manhattan frame of every image of a workspace, from its line segments at full resolution
// (OpenCV's LSD), seen through the image's COLMAP camera (priors/manhattan_frame.h).
#pragma once

#include <string>
#include <unordered_map>
#include <vector>

#include "base/camera.h"
#include "common/image_id.h"
#include "priors/manhattan_frame.h"

namespace colmapx {

struct ImageManhattanFrameOptions {
  // Segments shorter than this share of the image's larger side are left out (texture, not structure).
  double min_segment_length_fraction = 0.03;
  // A part's frame is the consensus of its images' frames: a few dozen decide it as well as thousands.
  // At most this many images of each part are analyzed (those of pairs across parts first).
  int max_images_per_part = 20;
  int num_threads = -1;  // images analyzed at once; -1: all hardware threads
  ManhattanFrameOptions frame;

  void Check() const;
};

// The segments of the image file as interpretation planes through `camera`. Throws std::runtime_error
// naming the file when it cannot be read or its size is not the camera's.
std::vector<LineSegmentPlane> DetectLineSegmentPlanes(const std::string& image_file, const colmap::Camera& camera,
                                                      double min_segment_length_fraction);

struct ImageToAnalyze {
  ImageId image_id = 0;
  std::string file;
  colmap::Camera camera;
};

// Every image's estimate (found or with its failure), keyed by image id; the images in parallel.
std::unordered_map<ImageId, ManhattanFrameEstimate> EstimateImageManhattanFrames(
    const std::vector<ImageToAnalyze>& images, const ImageManhattanFrameOptions& options);

}  // namespace colmapx
