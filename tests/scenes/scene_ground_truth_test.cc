// The rendered scenes' ground truth agrees with what POV-Ray drew: every marker sphere placed at a known
// scene point (poster and furniture corners) appears in the marker renders exactly where the ground-truth
// camera, through COLMAP's own camera model, projects it.
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/reconstruction.h"
#include "tests/support/test_support.h"
#include "util/bitmap.h"

namespace colmapx {
namespace {

struct Marker {
  Eigen::Vector3d position;
  double radius = 0.0;
};

std::vector<Marker> ReadMarkers(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Marker> markers;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Marker marker;
    fields >> marker.position.x() >> marker.position.y() >> marker.position.z() >> marker.radius;
    markers.push_back(marker);
  }
  return markers;
}

struct Projection {
  Eigen::Vector2d pixel;
  int window = 0;  // px, half-size of the window that holds the sphere's image
};

struct MarkerCheck {
  int num_checked = 0;
  double max_error_px = 0.0;
  double sum_error_px = 0.0;
  double unexplained_intensity = 0.0;  // light drawn away from every projected marker
  double total_intensity = 0.0;
};

// Intensity-weighted centroids of the linear marker render, in COLMAP's pixel convention (the centre of
// the top-left pixel is (0.5, 0.5)), around each projected marker.
MarkerCheck CheckMarkerImage(const colmap::Bitmap& bitmap, const std::vector<Projection>& projections) {
  MarkerCheck check;
  std::vector<std::vector<bool>> explained(bitmap.Height(), std::vector<bool>(bitmap.Width(), false));
  for (size_t i = 0; i < projections.size(); ++i) {
    const Eigen::Vector2d& p = projections[i].pixel;
    const int kWindow = projections[i].window;
    const int cx = static_cast<int>(std::floor(p.x())), cy = static_cast<int>(std::floor(p.y()));
    for (int y = cy - kWindow; y <= cy + kWindow; ++y)
      for (int x = cx - kWindow; x <= cx + kWindow; ++x)
        if (x >= 0 && y >= 0 && x < bitmap.Width() && y < bitmap.Height()) explained[y][x] = true;
    const bool inside = p.x() > kWindow + 2 && p.y() > kWindow + 2 && p.x() < bitmap.Width() - kWindow - 2 &&
                        p.y() < bitmap.Height() - kWindow - 2;
    bool isolated = true;
    for (size_t j = 0; j < projections.size(); ++j)
      if (j != i && (projections[j].pixel - p).norm() < kWindow + projections[j].window + 2) isolated = false;
    if (!inside || !isolated) continue;
    double weight = 0.0;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (int y = cy - kWindow; y <= cy + kWindow; ++y) {
      for (int x = cx - kWindow; x <= cx + kWindow; ++x) {
        colmap::BitmapColor<uint8_t> color;
        bitmap.GetPixel(x, y, &color);
        weight += color.r;
        centroid += color.r * Eigen::Vector2d(x + 0.5, y + 0.5);
      }
    }
    EXPECT_GT(weight, 255.0) << "no marker drawn near " << p.transpose();
    if (weight <= 255.0) continue;
    const double error = (centroid / weight - p).norm();
    ++check.num_checked;
    check.sum_error_px += error;
    check.max_error_px = std::max(check.max_error_px, error);
  }
  for (int y = 0; y < bitmap.Height(); ++y) {
    for (int x = 0; x < bitmap.Width(); ++x) {
      colmap::BitmapColor<uint8_t> color;
      bitmap.GetPixel(x, y, &color);
      check.total_intensity += color.r;
      if (!explained[y][x]) check.unexplained_intensity += color.r;
    }
  }
  return check;
}

class SceneGroundTruth : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneGroundTruth, MarkersLandWhereTheGroundTruthProjectsThem) {
  const std::filesystem::path scene = testing::SceneFolder(GetParam());
  ASSERT_TRUE(std::filesystem::exists(scene / "scene.json")) << "scene not rendered: " << scene;
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));

  colmap::Reconstruction ground_truth;
  ground_truth.ReadText((scene / "ground_truth").string());
  EXPECT_EQ(ground_truth.NumRegImages(), info["num_images"].get<size_t>());
  EXPECT_LE(ground_truth.NumRegImages(), 40u);
  std::map<std::string, colmap::image_t> id_of;
  for (const auto& [id, image] : ground_truth.Images()) {
    id_of[image.Name()] = id;
    colmap::Bitmap frame;
    ASSERT_TRUE(frame.Read((scene / "images" / image.Name()).string(), false)) << image.Name();
    EXPECT_EQ(frame.Width(), 640);
    EXPECT_EQ(frame.Height(), 480);
  }

  const std::vector<Marker> markers = ReadMarkers(scene / "markers" / "points.txt");
  ASSERT_GT(markers.size(), 20u);
  MarkerCheck total;
  int num_images = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scene / "markers")) {
    if (entry.path().extension() != ".png") continue;
    ++num_images;
    const colmap::Image& image = ground_truth.Image(id_of.at(entry.path().filename().string()));
    const colmap::Camera& camera = ground_truth.Camera(image.CameraId());
    std::vector<Projection> projections;
    for (const Marker& marker : markers) {
      const Eigen::Vector3d x = image.RotationMatrix() * marker.position + image.Tvec();
      if (x.z() < 0.1) continue;
      const double radius_px = camera.MeanFocalLength() * marker.radius / x.z();
      projections.push_back({camera.WorldToImage(x.hnormalized()), std::max(6, int(std::ceil(1.5 * radius_px)) + 3)});
    }
    colmap::Bitmap bitmap;
    ASSERT_TRUE(bitmap.Read(entry.path().string(), false));
    const MarkerCheck check = CheckMarkerImage(bitmap, projections);
    EXPECT_LT(check.unexplained_intensity, 1e-3 * check.total_intensity) << entry.path();
    total.num_checked += check.num_checked;
    total.sum_error_px += check.sum_error_px;
    total.max_error_px = std::max(total.max_error_px, check.max_error_px);
  }
  EXPECT_GE(num_images, 3);
  ASSERT_GE(total.num_checked, 15);
  // Half a pixel is the size of the principal-point mistake this test exists to catch; the rest is the
  // anti-aliasing of 8-bit renders (measured: mean 0.05 px, max 0.13 px).
  EXPECT_LT(total.max_error_px, 0.25);
  EXPECT_LT(total.sum_error_px / total.num_checked, 0.1);
  std::cout << GetParam() << ": " << total.num_checked << " markers, mean error "
            << total.sum_error_px / total.num_checked << " px, max " << total.max_error_px << " px\n";
}

INSTANTIATE_TEST_SUITE_P(Scenes, SceneGroundTruth,
                         ::testing::Values("room_turn", "tripod", "room_turn_90", "room_uturn",
                                           "room_turn_with_frames"));

}  // namespace
}  // namespace colmapx
