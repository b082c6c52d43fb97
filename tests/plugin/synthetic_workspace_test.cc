// The synthetic workspace of the stage benchmark is what it claims: the stock mapper (the COLMAP this
// project builds) reconstructs each walk as one model, with the cameras' true relative rotations.
#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "plugin/sfm/sparse_models.h"
#include "tests/support/synthetic_workspace.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

TEST(SyntheticWorkspace, TheStockMapperLeavesOneModelPerWalkWithTheTrueRotations) {
  const std::filesystem::path folder = testing::ScratchFolder("synthetic_workspace");
  testing::SyntheticWorkspaceOptions options;
  options.num_images = 60;
  options.num_walks = 2;
  const testing::SyntheticWorkspace workspace = MakeSyntheticWorkspace(folder / "workspace", options);
  std::filesystem::create_directories(folder / "sparse");
  const testing::CommandResult mapping =
      testing::RunCommand(testing::ColmapExtended() + " mapper --database_path " + workspace.database.string() +
                          " --image_path " + workspace.images.string() + " --output_path " +
                          (folder / "sparse").string());
  ASSERT_EQ(mapping.exit_code, 0) << mapping.output;
  const std::vector<SparseModel> models = ReadModelsOfDatabase(
      (folder / "sparse").string(), ReadDatabaseImageNames(workspace.database.string()), workspace.database.string());
  ASSERT_EQ(models.size(), 2u);
  for (const SparseModel& model : models) {
    EXPECT_EQ(model.registered_image_ids.size(), 30u) << model.path;
    const ImageId first = model.registered_image_ids.front();
    double worst_deg = 0.0;
    for (const ImageId id : model.registered_image_ids) {
      const Eigen::Matrix3d estimated = RelativeRotation(model.reconstruction.Image(first).RotationMatrix(),
                                                         model.reconstruction.Image(id).RotationMatrix());
      const Eigen::Matrix3d truth =
          RelativeRotation(workspace.cam_from_world.at(first), workspace.cam_from_world.at(id));
      worst_deg = std::max(worst_deg, GeodesicErrorDeg(estimated, truth));
    }
    EXPECT_LT(worst_deg, 0.2) << model.path;
  }
}

}  // namespace
}  // namespace colmapx
