// Stock COLMAP commands through colmap-extended on the rendered room_turn scene: features, exhaustive
// matching and mapping run headless and leave the scene in two or more models, which the stock Debian
// colmap reads, and which view_graph_analyzer explains.
#include <fstream>
#include <map>
#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/database.h"
#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

std::vector<fs::path> ModelFolders(const fs::path& sparse) {
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(sparse))
    if (fs::exists(entry.path() / "cameras.bin")) folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  return folders;
}

// Largest relative-rotation error between any two images of a model, against the ground truth.
double MaxRelativeRotationErrorDeg(const colmap::Reconstruction& model, const colmap::Reconstruction& truth) {
  std::map<std::string, Eigen::Matrix3d> true_rotation;
  for (const auto& [id, image] : truth.Images()) true_rotation[image.Name()] = image.RotationMatrix();
  double worst = 0.0;
  const auto& ids = model.RegImageIds();
  for (size_t i = 0; i < ids.size(); ++i) {
    for (size_t j = i + 1; j < ids.size(); ++j) {
      const colmap::Image& a = model.Image(ids[i]);
      const colmap::Image& b = model.Image(ids[j]);
      worst =
          std::max(worst, GeodesicErrorDeg(RelativeRotation(a.RotationMatrix(), b.RotationMatrix()),
                                           RelativeRotation(true_rotation.at(a.Name()), true_rotation.at(b.Name()))));
    }
  }
  return worst;
}

TEST(RoomTurnReconstruction, StockMappingGivesSeveralModelsThatDebianColmapReads) {
  const fs::path scene = testing::SceneFolder("room_turn");
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));
  const fs::path workspace = testing::RoomTurnWorkspace();
  fs::remove_all(workspace);
  fs::create_directories(workspace);
  const std::string database = (workspace / "database.db").string();
  const std::string images = (scene / "images").string();
  const std::string ours = testing::ColmapExtended();

  const testing::StockReconstruction stock = testing::RunStockReconstruction(scene, workspace);
  ASSERT_EQ(stock.features.exit_code, 0) << stock.features.output;
  ASSERT_EQ(stock.mapping.exit_code, 0) << stock.mapping.output;

  colmap::Reconstruction ground_truth;
  ground_truth.ReadText((scene / "ground_truth").string());
  const std::vector<fs::path> models = ModelFolders(workspace / "sparse");
  ASSERT_GE(models.size(), 2u) << "stock mapping joined the scene: it no longer tests bridging";
  for (const fs::path& folder : models) {
    colmap::Reconstruction model;
    model.Read(folder.string());
    EXPECT_GE(model.NumRegImages(), 10u);
    EXPECT_LT(MaxRelativeRotationErrorDeg(model, ground_truth), 0.5) << folder;
    // The stock Debian colmap reads the model we wrote.
    const auto analyzed = RunCommand(testing::DebianColmap() + " model_analyzer --path " + folder.string());
    ASSERT_EQ(analyzed.exit_code, 0) << analyzed.output;
    std::smatch match;
    ASSERT_TRUE(std::regex_search(analyzed.output, match, std::regex("Registered images: (\\d+)")));
    EXPECT_EQ(std::stoul(match[1]), model.NumRegImages());
  }

  // view_graph_analyzer explains the split: no verified pair links the models.
  const std::string report_path = (workspace / "view_graph.json").string();
  auto run = RunCommand(ours + " view_graph_analyzer --database_path " + database + " --input_path " +
                        (workspace / "sparse").string() + " --output_path " + report_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::cout << run.output;
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(report_path));
  EXPECT_EQ(report["models"].size(), models.size());
  EXPECT_GE(report["model_components"]["num_components"].get<int>(), 2);
  EXPECT_EQ(report["num_images"], info["num_images"]);

  // The stock Debian colmap maps a database that holds our rotation_priors table.
  const std::string with_priors = (workspace / "with_priors.db").string();
  fs::copy_file(database, with_priors);
  {
    colmap::Database db(with_priors);
    colmap::RotationPrior prior;
    prior.sigma = 0.1;
    prior.source = "test";
    db.WriteRotationPrior(1, 2, prior);
  }
  fs::create_directories(workspace / "sparse_debian");
  run = RunCommand(testing::DebianColmap() + " mapper --database_path " + with_priors + " --image_path " + images +
                   " --output_path " + (workspace / "sparse_debian").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_GE(ModelFolders(workspace / "sparse_debian").size(), 2u);
  EXPECT_EQ(colmap::Database(with_priors).NumRotationPriors(), 1u);
}

}  // namespace
}  // namespace colmapx
