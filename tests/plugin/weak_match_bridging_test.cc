// Bridging method 2 on a synthetic two-model scene written as a real COLMAP database and sparse models:
// model B shares no image with model A and only raw matches (plus outliers) between one image of each;
// a rotation prior links them. With the rotation known, those matches fix the direction, A's points the
// length and B's points its scale, so B's cameras land where they truly are; the co-located assumption
// misses by the baseline.
#include <fstream>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "base/database.h"
#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "plugin/sfm/model_bridging.h"
#include "priors/known_rotation_translation.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

constexpr double kFocal = 400.0, kWidth = 640.0, kHeight = 480.0;
// The synthetic scene has no image files: no Manhattan frames.
const std::string kNoImages;

Eigen::Matrix3d Yaw(double degrees) {
  return Eigen::AngleAxisd(DegToRad(degrees), Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
}

struct TrueCamera {
  std::string name;
  Eigen::Matrix3d cam_from_world;
  Eigen::Vector3d center;
  int group;  // 0: model A, 1: model B
};

struct Observation {
  int point;
  Eigen::Vector2d pixel;
};

class WeakMatchScene : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: CTest runs the two tests of this fixture in parallel processes.
    folder_ = testing::ScratchFolder(std::string("weak_match_bridging_") +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::normal_distribution<double> pixel_noise(0.0, 0.3);
    const auto cloud = [&](const Eigen::Vector3d& centre, const Eigen::Vector3d& extent, int count) {
      for (int k = 0; k < count; ++k) {
        points_.push_back(centre +
                          Eigen::Vector3d(u(random) - 0.5, u(random) - 0.5, u(random) - 0.5).cwiseProduct(extent));
      }
    };
    cloud({-1.0, 0.0, 6.5}, {6.0, 3.0, 3.0}, 400);  // in front of A
    cloud({6.5, 0.0, 6.0}, {3.0, 3.0, 6.0}, 400);   // in front of B
    cloud({4.0, 0.0, 6.0}, {1.4, 1.4, 1.4}, 30);    // seen by A's last and B's first images
    for (int k = 0; k < 7; ++k)
      cameras_.push_back({"a" + std::to_string(k), Yaw(3.0 * k), {-2.0 + 0.3 * k, 0.0, 0.0}, 0});
    for (int k = 0; k < 6; ++k)
      cameras_.push_back({"b" + std::to_string(k), Yaw(45.0 + 4.0 * k), {2.0 + 0.3 * k, 0.0, 1.0}, 1});
    for (const TrueCamera& camera : cameras_) {
      std::vector<Observation> seen;
      for (size_t p = 0; p < points_.size(); ++p) {
        const Eigen::Vector3d x = camera.cam_from_world * (points_[p] - camera.center);
        if (x.z() < 0.5) continue;
        const Eigen::Vector2d pixel(kFocal * x.x() / x.z() + kWidth / 2 + pixel_noise(random),
                                    kFocal * x.y() / x.z() + kHeight / 2 + pixel_noise(random));
        if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() >= kWidth || pixel.y() >= kHeight) continue;
        seen.push_back({static_cast<int>(p), pixel});
      }
      observations_.push_back(seen);
    }
    WriteDatabaseAndModels();
  }

  // Matches of images a and b: features of the same point (both see it).
  colmap::FeatureMatches TrueMatches(size_t a, size_t b) const {
    colmap::FeatureMatches matches;
    for (size_t i = 0; i < observations_[a].size(); ++i) {
      for (size_t j = 0; j < observations_[b].size(); ++j) {
        if (observations_[a][i].point == observations_[b][j].point) matches.emplace_back(i, j);
      }
    }
    return matches;
  }

  void WriteDatabaseAndModels() {
    database_ = (folder_ / "database.db").string();
    colmap::Database database(database_);
    colmap::Camera camera;
    camera.SetModelIdFromName("PINHOLE");
    camera.SetWidth(static_cast<size_t>(kWidth));
    camera.SetHeight(static_cast<size_t>(kHeight));
    camera.SetParams({kFocal, kFocal, kWidth / 2, kHeight / 2});
    camera.SetCameraId(database.WriteCamera(camera));
    // Model B lives in a frame of its own: x_B = s R x + c.
    const double s_b = 0.4;
    const Eigen::Matrix3d R_b = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Vector3d c_b(1.0, 2.0, 3.0);
    colmap::Reconstruction models[2];
    for (auto& model : models) model.AddCamera(camera);
    for (size_t k = 0; k < cameras_.size(); ++k) {
      colmap::Image image;
      image.SetName(cameras_[k].name);
      image.SetCameraId(camera.CameraId());
      image.SetImageId(database.WriteImage(image));
      ids_.push_back(image.ImageId());
      colmap::FeatureKeypoints keypoints;
      std::vector<Eigen::Vector2d> points2D;
      for (const Observation& o : observations_[k]) {
        keypoints.emplace_back(static_cast<float>(o.pixel.x()), static_cast<float>(o.pixel.y()));
        points2D.push_back(o.pixel);
      }
      database.WriteKeypoints(image.ImageId(), keypoints);
      image.SetPoints2D(points2D);
      const bool in_b = cameras_[k].group == 1;
      const Eigen::Matrix3d R =
          in_b ? Eigen::Matrix3d(cameras_[k].cam_from_world * R_b.transpose()) : cameras_[k].cam_from_world;
      const Eigen::Vector3d C = in_b ? Eigen::Vector3d(s_b * R_b * cameras_[k].center + c_b) : cameras_[k].center;
      image.SetQvec(QuaternionFromRotationMatrix(R));
      image.SetTvec(-R * C);
      models[cameras_[k].group].AddImage(image);
      models[cameras_[k].group].RegisterImage(image.ImageId());
    }
    for (size_t a = 0; a < cameras_.size(); ++a) {
      for (size_t b = a + 1; b < cameras_.size(); ++b) {
        colmap::FeatureMatches matches = TrueMatches(a, b);
        if (cameras_[a].group != cameras_[b].group) {
          if (cameras_[a].name != "a6" || cameras_[b].name != "b0") continue;   // the one weak link
          for (int k = 0; k < 4; ++k) matches.emplace_back(k * 7, k * 11 + 3);  // outliers
          database.WriteMatches(ids_[a], ids_[b], matches);
          num_weak_matches_ = static_cast<int>(matches.size());
          continue;
        }
        if (matches.size() < 15) continue;
        database.WriteMatches(ids_[a], ids_[b], matches);
        colmap::TwoViewGeometry geometry;
        geometry.config = colmap::TwoViewGeometry::CALIBRATED;
        geometry.inlier_matches = matches;
        database.WriteTwoViewGeometry(ids_[a], ids_[b], geometry);
      }
    }
    // Each model's points: those two of its images see, triangulated exactly (in the model's frame).
    for (int group = 0; group < 2; ++group) {
      for (size_t p = 0; p < points_.size(); ++p) {
        colmap::Track track;
        for (size_t k = 0; k < cameras_.size(); ++k) {
          if (cameras_[k].group != group) continue;
          for (size_t o = 0; o < observations_[k].size(); ++o) {
            if (observations_[k][o].point == static_cast<int>(p)) track.AddElement(ids_[k], o);
          }
        }
        if (track.Length() < 2) continue;
        models[group].AddPoint3D(group == 1 ? Eigen::Vector3d(s_b * R_b * points_[p] + c_b) : points_[p], track);
      }
    }
    for (int group = 0; group < 2; ++group) {
      const fs::path path = folder_ / "sparse" / std::to_string(group);
      fs::create_directories(path);
      models[group].Write(path.string());
    }
    colmap::RotationPrior prior;
    const size_t a6 = 6, b0 = 7;
    prior.qvec =
        QuaternionFromRotationMatrix(RelativeRotation(cameras_[a6].cam_from_world, cameras_[b0].cam_from_world));
    prior.sigma = DegToRad(2.0);
    prior.source = "test-only:ground-truth";
    database.WriteRotationPrior(ids_[a6], ids_[b0], prior);
  }

  // The worst camera-centre error of the bridged model against the truth (model A is in the true frame).
  double WorstCenterError(const BridgingResult& result) const {
    double worst = 0.0;
    for (size_t k = 0; k < cameras_.size(); ++k) {
      worst = std::max(worst, (result.reconstruction.Image(ids_[k]).ProjectionCenter() - cameras_[k].center).norm());
    }
    return worst;
  }

  fs::path folder_;
  std::string database_;
  std::vector<Eigen::Vector3d> points_;
  std::vector<TrueCamera> cameras_;
  std::vector<std::vector<Observation>> observations_;
  std::vector<colmap::image_t> ids_;
  int num_weak_matches_ = 0;
};

TEST_F(WeakMatchScene, WeakMatchesPlaceTheSecondModelWhereItIs) {
  ASSERT_GE(num_weak_matches_, 20);
  const BridgingResult result =
      BridgeModels(database_, (folder_ / "sparse").string(), kNoImages, ModelBridgingOptions());
  ASSERT_EQ(result.placements.size(), 2u);
  ASSERT_EQ(result.reconstruction.NumRegImages(), cameras_.size());
  const BridgePlacement& b = result.placements[1];
  EXPECT_EQ(b.method, PlacementMethod::kWeakMatches);
  EXPECT_NEAR(b.scale, 1.0 / 0.4, 0.05 / 0.4);
  EXPECT_GE(b.weak_match.num_inliers, num_weak_matches_ - 4 - 2);  // the true matches, not the outliers
  EXPECT_LE(b.weak_match.num_inliers, num_weak_matches_ - 2);
  EXPECT_GT(b.weak_match.num_anchor_points, 0);
  EXPECT_GT(b.weak_match.num_candidate_points, 0);
  EXPECT_DOUBLE_EQ(b.confidence, 0.8);
  // 0.3 px noise and a 2.4 m bridge: centimetres. The JSON names the method and the pair.
  EXPECT_LT(WorstCenterError(result), 0.05);
  const nlohmann::json json = BridgesToJson(result);
  EXPECT_EQ(json["placements"][1]["method"], "weak_matches");
  EXPECT_EQ(json["placements"][1]["weak_matches"]["image1"], "b0");
  EXPECT_EQ(json["placements"][1]["weak_matches"]["image2"], "a6");
}

TEST_F(WeakMatchScene, WithoutThemTheCoLocatedAssumptionMissesByTheBaseline) {
  ModelBridgingOptions options;
  options.use_weak_matches = false;
  const BridgingResult result = BridgeModels(database_, (folder_ / "sparse").string(), kNoImages, options);
  ASSERT_EQ(result.placements.size(), 2u);
  EXPECT_EQ(result.placements[1].method, PlacementMethod::kCoLocatedBridge);
  EXPECT_GT(WorstCenterError(result), 1.0);
}

// model_bridger never replaces what it did not write: neither the models it reads, nor the workspace
// around them, nor a folder holding a user's file.
TEST_F(WeakMatchScene, OutputThatIsAnInputOrHoldsOtherFilesIsRefused) {
  fs::create_directories(folder_ / "images");
  fs::create_directories(folder_ / "user_folder");
  std::ofstream(folder_ / "user_folder" / "notes.txt") << "mine\n";
  const std::map<std::string, std::string> before = testing::FolderDigests(folder_);
  for (const fs::path& output : {folder_ / "sparse", folder_ / "sparse" / "0", folder_, folder_ / "user_folder"}) {
    const testing::CommandResult run =
        testing::RunCommand(testing::ColmapExtended() + " model_bridger --database_path " + database_ +
                            " --image_path " + (folder_ / "images").string() + " --input_path " +
                            (folder_ / "sparse").string() + " --output_path " + output.string());
    EXPECT_NE(run.exit_code, 0) << output << "\n" << run.output;
    EXPECT_NE(run.output.find(output.string()), std::string::npos) << run.output;
  }
  EXPECT_EQ(testing::FolderDigests(folder_), before);
}

}  // namespace
}  // namespace colmapx
