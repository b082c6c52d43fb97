// bridged_reconstructor end to end through colmap-extended with the shipped weights: on room_turn, where
// stock COLMAP leaves two models, one model with every image; on tripod (pure rotation, stock COLMAP
// builds no model), every image in a rotation-only model. The Debian colmap reads both results.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

struct PipelineRun {
  testing::CommandResult command;
  nlohmann::json summary;
  fs::path workspace;
};

PipelineRun Reconstruct(const std::string& scene_name) {
  const fs::path scene = testing::SceneFolder(scene_name);
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));
  PipelineRun run;
  run.workspace = testing::ScratchFolder("bridged_reconstructor_" + scene_name);
  run.command = RunCommand(testing::ColmapExtended() + " bridged_reconstructor --image_path " +
                           (scene / "images").string() + " --workspace_path " + run.workspace.string() +
                           " --camera_model PINHOLE --camera_params " + info["camera_params"].get<std::string>() +
                           " --ground_truth_path " + (scene / "ground_truth").string());
  if (run.command.exit_code == 0) run.summary = nlohmann::json::parse(std::ifstream(run.workspace / "summary.json"));
  return run;
}

// The largest relative-rotation error against the ground truth over pairs of images of one capture group
// (the letter after the frame number: 000_A.png).
double MaxWithinGroupErrorDeg(const fs::path& model_path, const fs::path& truth_path) {
  colmap::Reconstruction model, truth;
  model.Read(model_path.string());
  truth.Read(truth_path.string());
  double worst = 0.0;
  for (const colmap::image_t a : model.RegImageIds()) {
    for (const colmap::image_t b : model.RegImageIds()) {
      const colmap::Image &image_a = model.Image(a), &image_b = model.Image(b);
      if (image_a.Name().substr(4, 1) != image_b.Name().substr(4, 1)) continue;
      worst = std::max(worst,
                       GeodesicErrorDeg(RelativeRotation(image_a.RotationMatrix(), image_b.RotationMatrix()),
                                        RelativeRotation(truth.FindImageWithName(image_a.Name())->RotationMatrix(),
                                                         truth.FindImageWithName(image_b.Name())->RotationMatrix())));
    }
  }
  return worst;
}

void ExpectDebianColmapReads(const fs::path& model, int images) {
  const auto analyzed = RunCommand(testing::DebianColmap() + " model_analyzer --path " + model.string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
  EXPECT_NE(analyzed.output.find("Registered images: " + std::to_string(images)), std::string::npos) << analyzed.output;
}

TEST(BridgedReconstructor, RoomTurnBecomesOneModelWithEveryImage) {
  const PipelineRun run = Reconstruct("room_turn");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  std::cout << std::ifstream(run.workspace / "summary.md").rdbuf() << std::endl;
  EXPECT_GE(run.summary["stock"]["models"].size(), 2u);
  EXPECT_EQ(run.summary["bridged"]["registered"], 26);
  EXPECT_GT(run.summary["num_rotation_priors"].get<int>(), 0);
  // Within each stock model the bridging, triangulation and prior-aware BA keep COLMAP's rotations: every
  // such pair within 1 deg of the ground truth (plugin/README.md: 0.04 deg worst). Across the bridge the
  // rotation is what the network's priors say; with the shipped weights (docs/accuracy.md: no better than
  // chance on no-overlap pairs) that is reported, not bounded.
  const nlohmann::json& error = run.summary["rotation_error"];
  EXPECT_LT(error["within_stock_models"]["max_deg"].get<double>(), 1.0);
  EXPECT_EQ(error["across_bridges"]["pairs"], 13 * 13);
  for (const char* picture : {"view_graph_before.png", "view_graph_after.png"}) {
    EXPECT_FALSE(cv::imread((run.workspace / picture).string()).empty()) << picture;
  }
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", 26);
}

TEST(BridgedReconstructor, TripodGetsARotationOnlyModelWithEveryImage) {
  const PipelineRun run = Reconstruct("tripod");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  EXPECT_EQ(run.summary["bridged"]["registered"], 36);
  EXPECT_EQ(run.summary["stock"]["models"].size(), 0u);
  // No stock model: every pair counts as bridged. Within a group of 12 the rotations come from COLMAP's
  // two-view geometries (homographies), across groups from the network.
  EXPECT_EQ(run.summary["rotation_error"]["across_bridges"]["pairs"], 36 * 35 / 2);
  EXPECT_LT(
      MaxWithinGroupErrorDeg(run.workspace / "sparse" / "bridged", testing::SceneFolder("tripod") / "ground_truth"),
      1.0);
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", 36);
}

}  // namespace
}  // namespace colmapx
