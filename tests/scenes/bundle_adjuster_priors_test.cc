// colmap_patches/0003 through `colmap-extended bundle_adjuster`: in a bridged room_turn model the two
// groups share no 3-D points, so a rotation of one group about the bridge is invisible to the
// reprojection error. Plain bundle adjustment leaves such a drift in place; with the database's rotation
// priors (--BundleAdjustment.use_rotation_priors) it pulls the bridge back.
#include <gtest/gtest.h>

#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/room_turn_workspace_fixture.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

bool InGroupB(const std::string& name) { return name.find("_B") != std::string::npos; }

// Rotates group B's cameras and the points only it sees by `rotation` about the camera centre of `pivot`.
void RotateGroupB(const Eigen::Matrix3d& rotation, const std::string& pivot, colmap::Reconstruction* model) {
  const Eigen::Vector3d p = model->FindImageWithName(pivot)->ProjectionCenter();
  for (const colmap::image_t id : model->RegImageIds()) {
    colmap::Image& image = model->Image(id);
    if (!InGroupB(image.Name())) continue;
    const Eigen::Vector3d center = p + rotation * (image.ProjectionCenter() - p);
    const Eigen::Matrix3d R = image.RotationMatrix() * rotation.transpose();
    image.SetQvec(QuaternionFromRotationMatrix(R));
    image.SetTvec(-R * center);
  }
  for (const colmap::point3D_t point_id : model->Point3DIds()) {
    colmap::Point3D& point = model->Point3D(point_id);
    bool only_b = true;
    for (const auto& element : point.Track().Elements()) only_b &= InGroupB(model->Image(element.image_id).Name());
    if (only_b) point.SetXYZ(p + rotation * (point.XYZ() - p));
  }
}

double BridgeErrorDeg(const colmap::Reconstruction& model, const colmap::Reconstruction& truth) {
  const auto relative = [](const colmap::Reconstruction& r) {
    return RelativeRotation(r.FindImageWithName("012_A.png")->RotationMatrix(),
                            r.FindImageWithName("013_B.png")->RotationMatrix());
  };
  return GeodesicErrorDeg(relative(model), relative(truth));
}

class BundleAdjusterRotationPriors : public testing::RoomTurnWorkspaceTest {};

TEST_F(BundleAdjusterRotationPriors, PlainAdjustmentLetsTheBridgeDriftPriorsHoldIt) {
  WriteBridgePriors();

  auto run = RunCommand(testing::ColmapExtended() + " model_bridger --database_path " + database_ + " --image_path " +
                        (scene_ / "images").string() + " --input_path " + SparseModels().string() + " --output_path " +
                        (folder_ / "bridged").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  colmap::Reconstruction drifted;
  drifted.Read((folder_ / "bridged").string());
  const double bridged_error = BridgeErrorDeg(drifted, ground_truth_);
  RotateGroupB(RotationMatrixFromAngleAxis(Eigen::Vector3d(0, 0, DegToRad(12.0))), "013_B.png", &drifted);
  fs::create_directories(folder_ / "drifted");
  drifted.Write((folder_ / "drifted").string());
  const double drifted_error = BridgeErrorDeg(drifted, ground_truth_);
  ASSERT_GT(drifted_error, 9.0);

  const auto adjust = [&](const std::string& name, const std::string& extra) {
    fs::create_directories(folder_ / name);
    const auto result =
        RunCommand(testing::ColmapExtended() + " bundle_adjuster --input_path " + (folder_ / "drifted").string() +
                   " --output_path " + (folder_ / name).string() + extra);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    colmap::Reconstruction adjusted;
    adjusted.Read((folder_ / name).string());
    return BridgeErrorDeg(adjusted, ground_truth_);
  };
  const double plain = adjust("plain", "");
  const double with_priors = adjust("priors", " --BundleAdjustment.use_rotation_priors 1 --database_path " + database_);
  std::cout << "bridge rotation error: bridged " << bridged_error << " deg, drifted by 12 deg " << drifted_error
            << " deg, plain BA " << plain << " deg, BA with priors " << with_priors << " deg\n";
  EXPECT_GT(plain, drifted_error - 1.0);  // nothing across the bridge constrains it
  // Back within what nine 5-deg priors determine (the 7 deg bound of the averaging tests); measured
  // 4.0 deg here against 2.4 deg after averaging, which weighs the same priors against other edges.
  EXPECT_LT(with_priors, 7.0);
  EXPECT_LT(with_priors, drifted_error / 2.0);

  // A prior-aware run without a database is refused.
  const auto refused =
      RunCommand(testing::ColmapExtended() + " bundle_adjuster --input_path " + (folder_ / "drifted").string() +
                 " --output_path " + (folder_ / "plain").string() + " --BundleAdjustment.use_rotation_priors 1");
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("needs an existing `database_path`"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace colmapx
