// bridged_reconstructor end to end through colmap-extended with the shipped weights, on room_turn (stock
// COLMAP leaves two models) and tripod (pure rotation, stock COLMAP builds no model): every part is either
// bridged with its rotation right across the bridge or kept apart with the reason in the summary. The
// Debian colmap reads the results.
#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <sqlite3.h>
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
  fs::path ground_truth;
};

PipelineRun Reconstruct(const std::string& scene_name) {
  const fs::path scene = testing::SceneFolder(scene_name);
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));
  PipelineRun run;
  run.workspace = testing::ScratchFolder("bridged_reconstructor_" + scene_name);
  run.ground_truth = scene / "ground_truth";
  run.command = RunCommand(testing::ColmapExtended() + " bridged_reconstructor --image_path " +
                           (scene / "images").string() + " --workspace_path " + run.workspace.string() +
                           " --camera_model PINHOLE --camera_params " + info["camera_params"].get<std::string>() +
                           " --ground_truth_path " + run.ground_truth.string());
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

// The errors against the truth of the priors the view graph kept, read from the workspace's database
// (SQLite, not the summary): every stored prior but those the summary lists as contradicted.
std::vector<double> KeptPriorErrorsDeg(const PipelineRun& run) {
  std::set<std::pair<std::string, std::string>> contradicted;
  for (const nlohmann::json& prior : run.summary["contradicted_network_priors"]) {
    contradicted.insert(std::minmax(prior["image1"].get<std::string>(), prior["image2"].get<std::string>()));
  }
  colmap::Reconstruction truth;
  truth.Read(run.ground_truth.string());
  sqlite3* handle = nullptr;
  EXPECT_EQ(sqlite3_open_v2((run.workspace / "database.db").c_str(), &handle, SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  const char* sql =
      "SELECT a.name, b.name, p.qw, p.qx, p.qy, p.qz FROM rotation_priors p "
      "JOIN images a ON a.image_id = p.image_id1 JOIN images b ON b.image_id = p.image_id2";
  sqlite3_stmt* statement = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(handle, sql, -1, &statement, nullptr), SQLITE_OK) << sqlite3_errmsg(handle);
  std::vector<double> errors;
  while (sqlite3_step(statement) == SQLITE_ROW) {
    const std::string name1 = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
    const std::string name2 = reinterpret_cast<const char*>(sqlite3_column_text(statement, 1));
    if (contradicted.count(std::minmax(name1, name2))) continue;
    const Eigen::Vector4d cam2_from_cam1(sqlite3_column_double(statement, 2), sqlite3_column_double(statement, 3),
                                         sqlite3_column_double(statement, 4), sqlite3_column_double(statement, 5));
    errors.push_back(GeodesicErrorDeg(RotationMatrixFromQuaternion(cam2_from_cam1),
                                      RelativeRotation(truth.FindImageWithName(name1)->RotationMatrix(),
                                                       truth.FindImageWithName(name2)->RotationMatrix())));
  }
  sqlite3_finalize(statement);
  sqlite3_close(handle);
  std::sort(errors.begin(), errors.end());
  return errors;
}

// The summary's row of the kept priors against the truth is what the database and the truth say.
void ExpectPriorErrorsOfTheDatabase(const PipelineRun& run) {
  const std::vector<double> errors = KeptPriorErrorsDeg(run);
  const nlohmann::json& priors = run.summary["rotation_error"]["rotation_priors"];
  EXPECT_EQ(errors.size(), run.summary["num_rotation_priors"].get<size_t>());
  if (errors.empty()) {
    EXPECT_TRUE(priors.is_null()) << priors.dump(2);
    return;
  }
  ASSERT_FALSE(priors.is_null());
  EXPECT_EQ(priors["pairs"].get<size_t>(), errors.size());
  EXPECT_NEAR(priors["median_deg"].get<double>(), errors[errors.size() / 2], 1e-6);
  EXPECT_NEAR(priors["max_deg"].get<double>(), errors.back(), 1e-6);
  EXPECT_GT(priors["median_sigma_deg"].get<double>(), 0.0);
}

void ExpectDebianColmapReads(const fs::path& model, int images) {
  const auto analyzed = RunCommand(testing::DebianColmap() + " model_analyzer --path " + model.string());
  ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
  EXPECT_NE(analyzed.output.find("Registered images: " + std::to_string(images)), std::string::npos) << analyzed.output;
}

// Right or refused: a part is merged only with its rotation within 5 deg of the truth across the bridge;
// a part kept apart is named in the verdict with the reason. Never a merge 10 deg wrong.
void ExpectBridgedCorrectlyOrRefused(const PipelineRun& run, int num_images) {
  const std::string verdict = run.summary["verdict"];
  std::ostringstream markdown_text;
  markdown_text << std::ifstream(run.workspace / "summary.md").rdbuf();
  const std::string markdown = markdown_text.str();
  EXPECT_NE(markdown.find("**" + verdict + "**"), std::string::npos) << markdown;
  const nlohmann::json& across = run.summary["rotation_error"]["across_bridges"];
  int bridged_images = 0, refused = 0;
  for (const nlohmann::json& decision : run.summary["decisions"]) {
    const std::string kind = decision["decision"];
    EXPECT_NE(kind, "forced");  // not without --Bridging.force
    if (kind == "refused" || kind == "no_evidence") {
      ++refused;
      EXPECT_FALSE(decision.value("reason", "").empty()) << decision.dump(2);
      EXPECT_NE(verdict.find(decision["what"].get<std::string>()), std::string::npos) << verdict;
    } else {
      bridged_images += decision["num_images"].get<int>();
    }
  }
  EXPECT_EQ(run.summary["bridged"]["registered"], bridged_images);
  ExpectPriorErrorsOfTheDatabase(run);
  if (refused == 0) {
    EXPECT_EQ(verdict.rfind("bridged:", 0), 0u) << verdict;
    EXPECT_EQ(bridged_images, num_images);
    ASSERT_FALSE(across.is_null());
    EXPECT_LE(across["max_deg"].get<double>(), 5.0) << verdict;
  } else {
    EXPECT_EQ(verdict.rfind("not bridged:", 0), 0u) << verdict;
    EXPECT_EQ(run.summary["kept_apart"]["images"].get<int>() + bridged_images, num_images);
    if (!across.is_null()) {
      EXPECT_LE(across["max_deg"].get<double>(), 5.0) << verdict;
    }
  }
}

TEST(BridgedReconstructor, RoomTurnIsBridgedWithinFiveDegreesOrRefusedWithTheReason) {
  const PipelineRun run = Reconstruct("room_turn");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  std::cout << std::ifstream(run.workspace / "summary.md").rdbuf() << std::endl;
  EXPECT_GE(run.summary["stock"]["models"].size(), 2u);
  // The network estimated priors across the turn: used, or left out where matching contradicts them.
  EXPECT_GT(run.summary["num_rotation_priors"].get<int>() + run.summary["contradicted_network_priors"].size(), 0u);
  if (run.summary["num_rotation_priors"].get<int>() == 0) {  // then the refusal says why
    EXPECT_NE(run.summary["verdict"].get<std::string>().find("network priors that claim overlap: "),
              std::string::npos)
        << run.summary["verdict"];
  }
  // Within each stock model the bridging, triangulation and prior-aware BA keep COLMAP's rotations: every
  // such pair within 1 deg of the ground truth (plugin/README.md: 0.04 deg worst).
  EXPECT_LT(run.summary["rotation_error"]["within_groups"]["max_deg"].get<double>(), 1.0);
  ExpectBridgedCorrectlyOrRefused(run, 26);
  for (const char* picture : {"view_graph_before.png", "view_graph_after.png"}) {
    EXPECT_FALSE(cv::imread((run.workspace / picture).string()).empty()) << picture;
  }
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", run.summary["bridged"]["registered"]);
}

TEST(BridgedReconstructor, TripodIsBridgedWithinFiveDegreesOrRefusedWithTheReason) {
  const PipelineRun run = Reconstruct("tripod");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  std::cout << std::ifstream(run.workspace / "summary.md").rdbuf() << std::endl;
  EXPECT_EQ(run.summary["stock"]["models"].size(), 0u);
  // No stock model: the parts are the three groups of 12 that COLMAP's two-view geometries (homographies)
  // join; within them the rotations are right.
  ASSERT_EQ(run.summary["decisions"].size(), 3u);
  for (const nlohmann::json& decision : run.summary["decisions"]) EXPECT_EQ(decision["num_images"], 12);
  EXPECT_LT(
      MaxWithinGroupErrorDeg(run.workspace / "sparse" / "bridged", testing::SceneFolder("tripod") / "ground_truth"),
      1.0);
  ExpectBridgedCorrectlyOrRefused(run, 36);
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", run.summary["bridged"]["registered"]);
}

// No-overlap turns of other angles (the bridge pairs are 90 and 180 deg apart): right or refused.
class NoOverlapTurn : public ::testing::TestWithParam<std::string> {};

TEST_P(NoOverlapTurn, IsBridgedWithinFiveDegreesOrRefusedWithTheReason) {
  const PipelineRun run = Reconstruct(GetParam());
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  std::cout << std::ifstream(run.workspace / "summary.md").rdbuf() << std::endl;
  ASSERT_GE(run.summary["stock"]["models"].size(), 2u) << "stock mapping joined the scene: it no longer tests bridging";
  EXPECT_LT(run.summary["rotation_error"]["within_groups"]["max_deg"].get<double>(), 1.0);
  ExpectBridgedCorrectlyOrRefused(run, 26);
}

INSTANTIATE_TEST_SUITE_P(Scenes, NoOverlapTurn, ::testing::Values("room_turn_90", "room_uturn"));

// Two frames taken inside the 120 deg turn: stock mapping still leaves two models, and the verified
// two-view geometries through the turn frames bridge them, without any help from the network.
TEST(BridgedReconstructor, FramesInsideTheTurnBridgeItFromVerifiedGeometry) {
  const PipelineRun run = Reconstruct("room_turn_with_frames");
  ASSERT_EQ(run.command.exit_code, 0) << run.command.output;
  std::cout << std::ifstream(run.workspace / "summary.md").rdbuf() << std::endl;
  ASSERT_GE(run.summary["stock"]["models"].size(), 2u) << "stock mapping joined the scene: it no longer tests bridging";
  EXPECT_EQ(run.summary["verdict"].get<std::string>().rfind("bridged:", 0), 0u) << run.summary["verdict"];
  EXPECT_EQ(run.summary["bridged"]["registered"], 28);
  EXPECT_LT(run.summary["rotation_error"]["across_bridges"]["max_deg"].get<double>(), 1.0);
  int geometric_pairs = 0;
  for (const nlohmann::json& decision : run.summary["decisions"]) {
    for (const nlohmann::json& pair : decision.value("pairs", nlohmann::json::array())) {
      geometric_pairs += pair["source"] == "two_view_geometry" && pair["inlier"].get<bool>();
    }
  }
  EXPECT_GT(geometric_pairs, 0);
  ExpectPriorErrorsOfTheDatabase(run);
  ExpectDebianColmapReads(run.workspace / "sparse" / "bridged", 28);
}

}  // namespace
}  // namespace colmapx
