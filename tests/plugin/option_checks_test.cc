// Every options struct's Check() through the commands that take it: one bad value each gives a non-zero
// exit, a message naming the option, and no file written or changed.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct BadOption {
  std::string command;  // the arguments after colmap-extended, with {F} for the scratch folder
  std::string named;    // what the message must name
};

std::string Substitute(std::string text, const std::string& folder) {
  for (size_t at = text.find("{F}"); at != std::string::npos; at = text.find("{F}")) text.replace(at, 3, folder);
  return text;
}

TEST(OptionChecks, EveryStructRefusesABadValueBeforeAnyWork) {
  const fs::path folder = testing::ScratchFolder("option_checks");
  testing::MakeDatabaseWithImages((folder / "database.db").string(), {"a.png", "b.png"});
  std::ofstream(folder / "pairs.txt") << "a.png b.png\n";
  fs::create_directories(folder / "images");
  const std::vector<BadOption> cases = {
      {"rotation_averager --database_path {F}/database.db --output_path {F}/out --ViewGraph.min_two_view_sigma_deg 0",
       "--ViewGraph.min_two_view_sigma_deg"},
      {"rotation_averager --database_path {F}/database.db --output_path {F}/out "
       "--RotationAveraging.max_edge_error_deg nan",
       "--RotationAveraging.max_edge_error_deg"},
      {"prior_pair_selector --database_path {F}/database.db --output_path {F}/out.txt --PriorPairs.max_pairs -1",
       "--PriorPairs.max_pairs"},
      {"model_bridger --database_path {F}/database.db --image_path {F}/images --input_path {F} --output_path {F}/out "
       "--Bridging.min_pose_priors_per_model 1",
       "--Bridging.min_pose_priors_per_model"},
      {"model_bridger --database_path {F}/database.db --image_path {F}/images --input_path {F} --output_path {F}/out "
       "--Bridging.min_weak_matches 0",
       "--Bridging.min_weak_matches"},
      {"model_bridger --database_path {F}/database.db --image_path {F}/images --input_path {F} --output_path {F}/out "
       "--Bridging.weak_match_max_error_deg -1",
       "--Bridging.weak_match_max_error_deg"},
      {"view_graph_analyzer --database_path {F}/database.db --output_path {F}/out.json --min_num_inliers -1",
       "--min_num_inliers"},
      {"rotation_prior_estimator --database_path {F}/database.db --image_path {F}/images --pairs_path {F}/pairs.txt "
       "--PriorEstimation.batch_size 0",
       "--PriorEstimation.batch_size"},
      {"rotation_prior_exporter --database_path {F}/database.db --output_path {F}/out --default_sigma_deg 0",
       "--default_sigma_deg"},
      {"rotation_prior_importer --database_path {F}/database.db --input_path {F} --format bal", "bal"},
      {"bridged_reconstructor --image_path {F}/images --workspace_path {F}/out --PriorEstimation.batch_size 0",
       "--PriorEstimation.batch_size"},
      {"rotation_estimator --image_path1 {F}/a.png --image_path2 {F}/b.png --output_path {F}/out.json "
       "--focal_length1 -5",
       "--focal_length1"},
      {"rotation_estimator --image_path1 {F}/a.png --image_path2 {F}/b.png --output_path {F}/out.json "
       "--manhattan_snap_max_sigmas -1",
       "--manhattan_snap_max_sigmas"},
      {"rotation_model_evaluator --manifest {F}/pairs.csv --output_path {F}/out --manhattan_snap_max_sigmas nan",
       "--manhattan_snap_max_sigmas"},
      {"attention_map_renderer --image_path1 {F}/a.png --image_path2 {F}/b.png --output_path {F}/out.png "
       "--panel_size 0",
       "--panel_size"},
      {"attention_map_renderer --image_path1 {F}/a.png --image_path2 {F}/b.png --output_path {F}/out.png --layer -2",
       "--layer"},
      {"rotation_model_evaluator --manifest {F}/pairs.csv --output_path {F}/out --max_pairs -1", "--max_pairs"},
      {"panorama_pair_generator --input_path {F}/images --output_path {F}/out --fov_deg 0", "--fov_deg"},
      {"rotation_model_trainer --train_manifest {F}/pairs.csv --output_path {F}/out.pt --batch_size 0", "--batch_size"},
      {"rotation_model_trainer --train_manifest {F}/pairs.csv --output_path {F}/out.pt --log_every 0", "--log_every"},
      {"rotation_model_trainer --train_manifest {F}/pairs.csv --output_path {F}/out.pt --steps -5", "--steps"},
      {"rotation_model_trainer --train_manifest {F}/pairs.csv --output_path {F}/out.pt --architecture resnet",
       "--architecture"},
      {"rotation_model_trainer --train_manifest {F}/pairs.csv --output_path {F}/out.pt --preset compact:num_heads=5",
       "model_dim must be divisible by num_heads"},
  };
  const std::map<std::string, std::string> before = testing::FolderDigests(folder);
  for (const BadOption& bad : cases) {
    const std::string arguments = Substitute(bad.command, folder.string());
    const testing::CommandResult run = testing::RunCommand(testing::ColmapExtended() + " " + arguments);
    EXPECT_NE(run.exit_code, 0) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find(bad.named), std::string::npos) << arguments << "\n" << run.output;
    EXPECT_EQ(testing::FolderDigests(folder), before) << arguments;
  }
}

}  // namespace
}  // namespace colmapx
