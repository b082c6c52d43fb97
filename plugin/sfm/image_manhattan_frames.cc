#include "plugin/sfm/image_manhattan_frames.h"

#include <algorithm>
#include <stdexcept>

#include <Eigen/Geometry>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/option_checks.h"
#include "common/threads.h"

namespace colmapx {
namespace {

// LSD puts pixel centres at integer coordinates, COLMAP at half-integers.
Eigen::Vector3d RayOfPixel(const colmap::Camera& camera, float x, float y) {
  return camera.ImageToWorld(Eigen::Vector2d(x + 0.5, y + 0.5)).homogeneous();
}

}  // namespace

void ImageManhattanFrameOptions::Check() const {
  CheckOptionInRange("Manhattan.min_segment_length_fraction", min_segment_length_fraction, 0.0, 1.0);
  CheckOptionPositive("Manhattan.max_images_per_part", max_images_per_part);
  frame.Check();
}

std::vector<LineSegmentPlane> DetectLineSegmentPlanes(const std::string& image_file, const colmap::Camera& camera,
                                                      double min_segment_length_fraction) {
  const cv::Mat image = cv::imread(image_file, cv::IMREAD_GRAYSCALE);
  if (image.empty()) throw std::runtime_error(image_file + ": cannot be read as an image");
  if (static_cast<size_t>(image.cols) != camera.Width() || static_cast<size_t>(image.rows) != camera.Height()) {
    throw std::runtime_error(image_file + ": is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                             " pixels, its camera " + std::to_string(camera.Width()) + "x" +
                             std::to_string(camera.Height()));
  }
  std::vector<cv::Vec4f> lines;
  cv::createLineSegmentDetector(cv::LSD_REFINE_STD)->detect(image, lines);
  const double min_length = min_segment_length_fraction * std::max(image.cols, image.rows);
  std::vector<LineSegmentPlane> planes;
  for (const cv::Vec4f& line : lines) {
    const double length = std::hypot(line[2] - line[0], line[3] - line[1]);
    if (length < min_length) continue;
    const Eigen::Vector3d normal = RayOfPixel(camera, line[0], line[1]).cross(RayOfPixel(camera, line[2], line[3]));
    if (!(normal.norm() > 0)) continue;
    planes.push_back({normal.normalized(), length});
  }
  return planes;
}

std::unordered_map<ImageId, ManhattanFrameEstimate> EstimateImageManhattanFrames(
    const std::vector<ImageToAnalyze>& images, const ImageManhattanFrameOptions& options) {
  std::vector<ManhattanFrameEstimate> found(images.size());
  ParallelFor(images.size(), options.num_threads, [&](size_t k) {
    found[k] = EstimateManhattanFrame(
        DetectLineSegmentPlanes(images[k].file, images[k].camera, options.min_segment_length_fraction), options.frame);
  });
  std::unordered_map<ImageId, ManhattanFrameEstimate> estimates;
  for (size_t k = 0; k < images.size(); ++k) estimates[images[k].image_id] = std::move(found[k]);
  return estimates;
}

}  // namespace colmapx
