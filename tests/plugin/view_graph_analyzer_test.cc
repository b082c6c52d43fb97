// view_graph_analyzer through the real colmap-extended binary, on a database written with the patched
// COLMAP API and sparse models in COLMAP's text format.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/database.h"
#include "priors/connected_components.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::RunCommand;

class ViewGraphAnalyzer : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = testing::ScratchFolder(std::string("ViewGraphAnalyzer_") +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    database_path_ = (folder_ / "database.db").string();
    testing::MakeDatabaseWithImages(database_path_,
                                    {"img1.png", "img2.png", "img3.png", "img4.png", "img5.png", "img6.png"});
    colmap::Database database(database_path_);
    const auto add_pair = [&](colmap::image_t a, colmap::image_t b, int inliers, int config) {
      colmap::TwoViewGeometry geometry;
      geometry.config = config;
      for (int k = 0; k < inliers; ++k) geometry.inlier_matches.emplace_back(k, k);
      database.WriteTwoViewGeometry(a, b, geometry);
    };
    add_pair(1, 2, 100, colmap::TwoViewGeometry::CALIBRATED);
    add_pair(3, 2, 80, colmap::TwoViewGeometry::PLANAR_OR_PANORAMIC);
    add_pair(4, 5, 50, colmap::TwoViewGeometry::CALIBRATED);
    add_pair(3, 4, 10, colmap::TwoViewGeometry::CALIBRATED);  // below min_num_inliers
    add_pair(2, 4, 30, colmap::TwoViewGeometry::WATERMARK);
    add_pair(5, 6, 40, colmap::TwoViewGeometry::UNCALIBRATED);
    add_pair(1, 6, 0, colmap::TwoViewGeometry::DEGENERATE);
    testing::WriteTextModelWithoutPoints(folder_ / "sparse" / "0", {{1, "img1.png"}, {2, "img2.png"}, {3, "img3.png"}});
    testing::WriteTextModelWithoutPoints(folder_ / "sparse" / "1", {{4, "img4.png"}, {5, "img5.png"}});
  }

  std::filesystem::path folder_;
  std::string database_path_;
};

TEST_F(ViewGraphAnalyzer, ReportsComponentsUnregisteredImagesAndPairsBetweenModels) {
  const std::string json_path = (folder_ / "report.json").string();
  const auto run = RunCommand(testing::ColmapExtended() + " view_graph_analyzer --database_path " + database_path_ +
                              " --input_path " + (folder_ / "sparse").string() + " --output_path " + json_path);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("Verified-pair graph: 1 connected component(s)"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("WATERMARK"), std::string::npos) << run.output;

  const nlohmann::json report = nlohmann::json::parse(std::ifstream(json_path));
  EXPECT_EQ(report["num_images"], 6);
  EXPECT_EQ(report["num_verified_pairs"], 5);
  EXPECT_EQ(report["verified_pair_graph"]["num_components"], 1);
  ASSERT_EQ(report["models"].size(), 2u);
  EXPECT_EQ(report["models"][0]["num_registered_images"], 3);
  EXPECT_EQ(report["model_components"]["num_components"], 2);
  ASSERT_EQ(report["unregistered_images"].size(), 1u);
  EXPECT_EQ(report["unregistered_images"][0]["name"], "img6.png");
  ASSERT_EQ(report["pairs_between_model_components"].size(), 1u);
  const auto& bridge = report["pairs_between_model_components"][0];
  EXPECT_EQ(bridge["name1"], "img2.png");
  EXPECT_EQ(bridge["name2"], "img4.png");
  EXPECT_EQ(bridge["num_inliers"], 30);
  EXPECT_EQ(bridge["config"], "WATERMARK");
  ASSERT_EQ(report["pairs_with_unregistered_images"].size(), 1u);
  EXPECT_EQ(report["pairs_with_unregistered_images"][0]["num_inliers"], 40);
}

TEST_F(ViewGraphAnalyzer, ReadsOptionsFromAProjectFileLikeStockCommands) {
  const std::string ini = (folder_ / "project.ini").string();
  std::ofstream(ini) << "database_path=" << database_path_ << "\nmin_num_inliers=60\n";
  const auto run = RunCommand(testing::ColmapExtended() + " view_graph_analyzer --project_path " + ini);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // Only (1,2) and (2,3) reach 60 inliers: {1,2,3} and four singletons.
  EXPECT_NE(run.output.find("2 verified pairs with >= 60 inliers"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("Verified-pair graph: 4 connected component(s)"), std::string::npos) << run.output;
}

TEST_F(ViewGraphAnalyzer, FailsClearlyOnBadInputAndWritesNothing) {
  const std::string json_path = (folder_ / "report.json").string();
  const std::string missing = (folder_ / "missing.db").string();
  auto run = RunCommand(testing::ColmapExtended() + " view_graph_analyzer --database_path " + missing +
                        " --output_path " + json_path);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find(missing + ": database does not exist"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(missing));
  EXPECT_FALSE(std::filesystem::exists(json_path));

  testing::WriteTextModelWithoutPoints(folder_ / "empty" / "0", {});
  run = RunCommand(testing::ColmapExtended() + " view_graph_analyzer --database_path " + database_path_ +
                   " --input_path " + (folder_ / "empty").string() + " --output_path " + json_path);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("the model has no registered images"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(json_path));

  testing::WriteTextModelWithoutPoints(folder_ / "foreign" / "0", {{2, "other_name.png"}});
  run = RunCommand(testing::ColmapExtended() + " view_graph_analyzer --database_path " + database_path_ +
                   " --input_path " + (folder_ / "foreign").string() + " --output_path " + json_path);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("belongs to another database"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(json_path));
}

}  // namespace
}  // namespace colmapx
