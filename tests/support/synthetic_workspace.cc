#include "tests/support/synthetic_workspace.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 640, kHeight = 480;
constexpr double kFocal = 320.0;  // 90 degrees of horizontal field of view, as the network's crops
constexpr double kPixelNoise = 0.5;
constexpr int kMinInliers = 15;  // the mapper's Mapper.min_num_matches

struct WallPoint {
  Eigen::Vector3d position;
  cv::Scalar colour;
};

struct Camera {
  Eigen::Matrix3d cam_from_world;
  Eigen::Vector3d translation;
  std::vector<int> point_ids;          // visible wall points, ascending
  std::vector<Eigen::Vector2d> pixels;  // their projections, in the same order
};

Eigen::Matrix3d CrossProductMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// A walk's frame: cameras advance along x at 1.6 m height looking along +y at a wall 3-6 m away. Walks are
// placed far apart and turned, so that no two share a view.
Eigen::Matrix3d WalkToWorld(int walk) {
  return Eigen::AngleAxisd(DegToRad(72.0 * walk), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Vector3d WalkOrigin(int walk) { return {1000.0 * walk, 0.0, 0.0}; }

std::vector<WallPoint> MakeWall(int walk, double length_m, const SyntheticWorkspaceOptions& options,
                                std::mt19937* rng) {
  const double x0 = -6.0, x1 = length_m + 6.0, z0 = -2.5, z1 = 5.7;
  const int count = static_cast<int>(options.points_per_m2 * (x1 - x0) * (z1 - z0));
  std::uniform_real_distribution<double> x(x0, x1), y(3.0, 6.0), z(z0, z1), shade(30.0, 230.0);
  std::vector<WallPoint> wall(count);
  for (WallPoint& point : wall) {
    point.position = WalkToWorld(walk) * Eigen::Vector3d(x(*rng), y(*rng), z(*rng)) + WalkOrigin(walk);
    point.colour = cv::Scalar(shade(*rng), shade(*rng), shade(*rng));
  }
  return wall;
}

Camera MakeCamera(int walk, int index, const SyntheticWorkspaceOptions& options, const std::vector<WallPoint>& wall,
                  int first_point_id, std::mt19937* rng) {
  std::uniform_real_distribution<double> yaw(-5.0, 5.0), pitch(-3.0, 3.0), offset(-0.1, 0.1);
  Eigen::Matrix3d looking_along_y;  // rows: right = +x, down = -z, forward = +y
  looking_along_y << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const Eigen::Matrix3d jitter =
      (Eigen::AngleAxisd(DegToRad(pitch(*rng)), Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(DegToRad(yaw(*rng)), Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d centre_in_walk(index * options.step_m, offset(*rng), 1.6 + offset(*rng));
  Camera camera;
  camera.cam_from_world = jitter * looking_along_y * WalkToWorld(walk).transpose();
  camera.translation = -camera.cam_from_world * (WalkToWorld(walk) * centre_in_walk + WalkOrigin(walk));
  std::normal_distribution<double> noise(0.0, kPixelNoise);
  for (size_t k = 0; k < wall.size(); ++k) {
    const Eigen::Vector3d in_camera = camera.cam_from_world * wall[k].position + camera.translation;
    if (in_camera.z() < 0.5) continue;
    const Eigen::Vector2d pixel(kFocal * in_camera.x() / in_camera.z() + kWidth / 2.0,
                                kFocal * in_camera.y() / in_camera.z() + kHeight / 2.0);
    if (pixel.x() < 2 || pixel.y() < 2 || pixel.x() > kWidth - 2 || pixel.y() > kHeight - 2) continue;
    camera.point_ids.push_back(first_point_id + static_cast<int>(k));
    camera.pixels.push_back(pixel + Eigen::Vector2d(noise(*rng), noise(*rng)));
  }
  return camera;
}

void WriteImageFile(const fs::path& path, const Camera& camera, const std::vector<WallPoint>& wall,
                    int first_point_id) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(96, 104, 112));
  for (size_t k = 0; k < camera.point_ids.size(); ++k) {
    const cv::Point centre(static_cast<int>(camera.pixels[k].x()), static_cast<int>(camera.pixels[k].y()));
    cv::circle(image, centre, 3, wall[camera.point_ids[k] - first_point_id].colour, cv::FILLED);
  }
  if (!cv::imwrite(path.string(), image)) throw std::runtime_error(path.string() + ": cannot be written");
}

// Keypoints: the wall's projections, then clutter at random places.
colmap::FeatureKeypoints Keypoints(const Camera& camera, int clutter, std::mt19937* rng) {
  std::uniform_real_distribution<float> x(0.0f, kWidth), y(0.0f, kHeight);
  colmap::FeatureKeypoints keypoints;
  for (const Eigen::Vector2d& pixel : camera.pixels) keypoints.emplace_back(pixel.x(), pixel.y());
  for (int k = 0; k < clutter; ++k) keypoints.emplace_back(x(*rng), y(*rng));
  return keypoints;
}

colmap::FeatureMatches SharedPointMatches(const Camera& camera1, const Camera& camera2) {
  colmap::FeatureMatches matches;
  size_t a = 0, b = 0;
  while (a < camera1.point_ids.size() && b < camera2.point_ids.size()) {
    if (camera1.point_ids[a] < camera2.point_ids[b]) {
      ++a;
    } else if (camera2.point_ids[b] < camera1.point_ids[a]) {
      ++b;
    } else {
      matches.emplace_back(a++, b++);
    }
  }
  return matches;
}

colmap::TwoViewGeometry CalibratedGeometry(const Camera& camera1, const Camera& camera2,
                                           const colmap::FeatureMatches& inliers) {
  const Eigen::Matrix3d rotation = RelativeRotation(camera1.cam_from_world, camera2.cam_from_world);
  const Eigen::Vector3d translation = camera2.translation - rotation * camera1.translation;
  Eigen::Matrix3d calibration;
  calibration << kFocal, 0, kWidth / 2.0, 0, kFocal, kHeight / 2.0, 0, 0, 1;
  colmap::TwoViewGeometry geometry;
  geometry.config = colmap::TwoViewGeometry::CALIBRATED;
  geometry.E = CrossProductMatrix(translation.normalized()) * rotation;
  geometry.F = calibration.inverse().transpose() * geometry.E * calibration.inverse();
  geometry.inlier_matches = inliers;
  return geometry;
}

}  // namespace

SyntheticWorkspace MakeSyntheticWorkspace(const fs::path& folder, const SyntheticWorkspaceOptions& options) {
  if (options.num_walks < 1 || options.num_images < 2 * options.num_walks || options.match_window < 1) {
    throw std::invalid_argument("synthetic workspace: at least 2 images per walk and a match window of 1");
  }
  fs::remove_all(folder);
  SyntheticWorkspace workspace{folder / "database.db", folder / "images", {}, 0, 0, 0.0};
  fs::create_directories(workspace.images);
  std::mt19937 rng(options.seed);
  colmap::Database database(workspace.database.string());
  colmap::DatabaseTransaction transaction(&database);
  colmap::Camera camera_model;
  camera_model.InitializeWithName("PINHOLE", kFocal, kWidth, kHeight);
  const colmap::camera_t camera_id = database.WriteCamera(camera_model);
  long total_inliers = 0;
  for (int walk = 0; walk < options.num_walks; ++walk) {
    const int first = walk * (options.num_images / options.num_walks);
    const int count = walk + 1 == options.num_walks ? options.num_images - first : options.num_images / options.num_walks;
    const std::vector<WallPoint> wall = MakeWall(walk, count * options.step_m, options, &rng);
    const int first_point_id = workspace.num_points;
    workspace.num_points += static_cast<int>(wall.size());
    std::vector<Camera> cameras;
    std::vector<colmap::image_t> image_ids;
    for (int index = 0; index < count; ++index) {
      cameras.push_back(MakeCamera(walk, index, options, wall, first_point_id, &rng));
      char name[64];
      std::snprintf(name, sizeof(name), "walk%d_%05d.jpg", walk, first + index);
      WriteImageFile(workspace.images / name, cameras.back(), wall, first_point_id);
      colmap::Image image;
      image.SetName(name);
      image.SetCameraId(camera_id);
      image_ids.push_back(database.WriteImage(image));
      database.WriteKeypoints(image_ids.back(), Keypoints(cameras.back(), options.clutter_keypoints, &rng));
      workspace.cam_from_world[image_ids.back()] = cameras.back().cam_from_world;
    }
    for (int i = 0; i < count; ++i) {
      for (int j = i + 1; j <= std::min(count - 1, i + options.match_window); ++j) {
        const colmap::FeatureMatches inliers = SharedPointMatches(cameras[i], cameras[j]);
        if (static_cast<int>(inliers.size()) < kMinInliers) continue;
        colmap::FeatureMatches raw = inliers;
        const int num_outliers =
            options.clutter_keypoints > 0 ? static_cast<int>(options.outlier_match_ratio * inliers.size()) : 0;
        for (int k = 0; k < num_outliers; ++k) {
          // Clutter keypoints follow the wall's projections in every image.
          raw.emplace_back(cameras[i].point_ids.size() + (k % options.clutter_keypoints),
                           cameras[j].point_ids.size() + ((k * 7 + 3) % options.clutter_keypoints));
        }
        database.WriteMatches(image_ids[i], image_ids[j], raw);
        database.WriteTwoViewGeometry(image_ids[i], image_ids[j], CalibratedGeometry(cameras[i], cameras[j], inliers));
        ++workspace.num_verified_pairs;
        total_inliers += static_cast<long>(inliers.size());
      }
    }
  }
  workspace.mean_inliers = workspace.num_verified_pairs ? double(total_inliers) / workspace.num_verified_pairs : 0.0;
  return workspace;
}

double WorstRotationErrorDeg(const colmap::Reconstruction& reconstruction, const SyntheticWorkspace& workspace) {
  const std::vector<colmap::image_t>& ids = reconstruction.RegImageIds();
  double worst_deg = 0.0;
  for (const colmap::image_t id : ids) {
    const Eigen::Matrix3d estimated = RelativeRotation(reconstruction.Image(ids.front()).RotationMatrix(),
                                                       reconstruction.Image(id).RotationMatrix());
    const Eigen::Matrix3d truth = RelativeRotation(workspace.cam_from_world.at(ids.front()), workspace.cam_from_world.at(id));
    worst_deg = std::max(worst_deg, GeodesicErrorDeg(estimated, truth));
  }
  return worst_deg;
}

}  // namespace colmapx::testing
