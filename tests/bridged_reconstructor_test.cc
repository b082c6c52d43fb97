// bridged_reconstructor end to end through colmap-extended with the shipped weights: on room_turn, where
// stock COLMAP leaves two models, one model with every image; on tripod (pure rotation, stock COLMAP
// builds no model), every image in a rotation-only model. The Debian colmap reads both results.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base/reconstruction.h"
#include "priors/rotation_conventions.h"
#include "tests/test_support.h"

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
  // The bridge's rotation is the averaged network priors' (the within-model rotations are COLMAP's, ~0.1 deg).
  // Bound: ROOM_TURN_MAX_ROTATION_ERROR_DEG, from the network's measured accuracy on this scene's pairs
  // (model/README.md).
  EXPECT_LT(run.summary["rotation_error"]["max_deg"].get<double>(), ROOM_TURN_MAX_ROTATION_ERROR_DEG);
  for (const char* picture : {"view_graph_before.png", "view_graph_after.png"}) {
    EXPECT_FALSE(cv::imread((run.workspace / picture).string()).empty()) << picture;
  }
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", 26);
}

TEST(BridgedReconstructor, TripodGetsARotationOnlyModelWithEveryImage) {
  const PipelineRun run = Reconstruct("tripod");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  EXPECT_EQ(run.summary["bridged"]["registered"], 36);
  EXPECT_LT(run.summary["rotation_error"]["max_deg"].get<double>(), TRIPOD_MAX_ROTATION_ERROR_DEG);
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", 36);
}

}  // namespace
}  // namespace colmapx
