// Every command of the binary on bad input: missing, empty, random and foreign files, damaged models, bad
// prior rows, outputs that name an input, and bad numbers. Each case runs on a fresh copy of a small
// workspace and must exit non-zero without a signal, name the file or option in its message, and leave the
// workspace exactly as it was (every file's digest; no partial output).
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <opencv2/imgcodecs.hpp>

#include "base/database.h"
#include "base/reconstruction.h"
#include "common/file_digest.h"
#include "model/shipped_weights.h"
#include "model/weights_sidecar.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct BadInputCase {
  std::string what;       // the bad input, for the failure message
  std::string arguments;  // {ws}, {db}, {images}, {models}, {model} are replaced by the workspace's paths
  std::string expected;   // a fragment of the error message
  std::function<void(const fs::path& workspace)> damage = [](const fs::path&) {};
};

void WriteBytes(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::string RandomBytes(size_t n) {
  std::mt19937 random(7);
  std::string bytes(n, '\0');
  for (char& c : bytes) c = static_cast<char>(random() & 0xff);
  return bytes;
}

void ExecuteSql(const fs::path& database, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(database.c_str(), &handle), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(handle);
}

std::string PriorRow(long long pair_id, int id1, int id2, const std::string& quaternion, const std::string& rest) {
  return "INSERT INTO rotation_priors (pair_id, image_id1, image_id2, qw, qx, qy, qz, sigma, covariance, source) "
         "VALUES (" +
         std::to_string(pair_id) + ", " + std::to_string(id1) + ", " + std::to_string(id2) + ", " + quaternion + ", " +
         rest + ");";
}

long long PairId(int id1, int id2) { return static_cast<long long>(colmap::Database::kMaxNumImages) * id1 + id2; }

// Rewrites the binary model of `folder` as text, with `edit` applied to every camera line of cameras.txt.
void RewriteCamerasText(const fs::path& folder, const std::function<void(std::string*)>& edit) {
  colmap::Reconstruction model;
  model.Read(folder.string());
  for (const char* name : {"cameras.bin", "images.bin", "points3D.bin"}) fs::remove(folder / name);
  model.WriteText(folder.string());
  std::ifstream input(folder / "cameras.txt");
  std::string text;
  for (std::string line; std::getline(input, line);) {
    if (!line.empty() && line[0] != '#') edit(&line);
    text += line + "\n";
  }
  WriteBytes(folder / "cameras.txt", text);
}

class BadInput : public ::testing::Test {
 protected:
  // A database with three images (one camera), the images, one binary model of images 1 and 2, and one export;
  // per test, as CTest runs the tests in parallel processes.
  void SetUp() override {
    folder_ = testing::ScratchFolder(std::string("bad_input/") +
                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    template_ = folder_ / "template";
    fs::create_directories(template_ / "images");
    for (const std::string name : {"a.png", "b.png", "c.png"}) {
      cv::Mat image(96, 128, CV_8UC3);
      cv::randu(image, 0, 255);
      cv::imwrite((template_ / "images" / name).string(), image);
    }
    testing::MakeDatabaseWithImages((template_ / "database.db").string(), {"a.png", "b.png", "c.png"});
    testing::WriteTextModelWithoutPoints(template_ / "text_model", {{1, "a.png"}, {2, "b.png"}});
    colmap::Reconstruction model;
    model.Read((template_ / "text_model").string());
    fs::create_directories(template_ / "sparse" / "0");
    model.Write((template_ / "sparse" / "0").string());
    fs::remove_all(template_ / "text_model");
    fs::create_directories(template_ / "priors");
    WriteBytes(template_ / "priors" / "relative_poses.txt", "a.png b.png 1 0 0 0 0 0 0 2.0 test\n");
  }

  void Expect(const std::vector<BadInputCase>& cases) {
    int k = 0;
    for (const BadInputCase& c : cases) {
      const fs::path ws = folder_ / std::to_string(k++);
      fs::copy(template_, ws, fs::copy_options::recursive);
      c.damage(ws);
      std::string arguments = c.arguments;
      for (const auto& [key, value] : std::vector<std::pair<std::string, fs::path>>{{"{db}", ws / "database.db"},
                                                                                    {"{images}", ws / "images"},
                                                                                    {"{models}", ws / "sparse"},
                                                                                    {"{model}", ws / "sparse" / "0"},
                                                                                    {"{ws}", ws}}) {
        for (size_t at; (at = arguments.find(key)) != std::string::npos;) arguments.replace(at, key.size(), value);
      }
      const auto before = testing::FolderDigests(ws);
      const testing::CommandResult run = testing::RunCommand(testing::ColmapExtended() + " " + arguments);
      SCOPED_TRACE(c.what + ": colmap-extended " + arguments + "\n" + run.output);
      EXPECT_GT(run.exit_code, 0);
      EXPECT_LT(run.exit_code, 128) << "killed by a signal";
      EXPECT_NE(run.output.find(c.expected), std::string::npos) << "message does not say: " << c.expected;
      EXPECT_EQ(testing::FolderDigests(ws), before) << "the workspace changed";
    }
  }

  fs::path folder_, template_;
};

// The commands that read a folder of sparse models, each with its outputs inside the workspace.
const std::vector<std::string>& ModelReadingCommands() {
  static const std::vector<std::string> commands = {
      "view_graph_analyzer --database_path {db} --input_path {models} --output_path {ws}/report.json",
      "rotation_averager --database_path {db} --input_path {models} --output_path {ws}/averaged",
      "prior_pair_selector --database_path {db} --input_path {models} --output_path {ws}/pairs.txt",
      "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {ws}/bridged",
      "rotation_prior_estimator --database_path {db} --image_path {images} --input_path {models}",
      "bundle_adjuster --input_path {model} --output_path {ws}/images"};
  return commands;
}

TEST_F(BadInput, DamagedModelFilesAreNamedNeverAborted) {
  const std::vector<std::tuple<std::string, std::string, std::function<void(const fs::path&)>>> damages = {
      {"empty cameras.bin", "cameras.bin", [](const fs::path& ws) { WriteBytes(ws / "sparse/0/cameras.bin", ""); }},
      {"no points3D.bin", "not a sparse model", [](const fs::path& ws) { fs::remove(ws / "sparse/0/points3D.bin"); }},
      {"random images.bin", "images.bin",
       [](const fs::path& ws) { WriteBytes(ws / "sparse/0/images.bin", RandomBytes(4096)); }},
      {"truncated images.bin", "images.bin",
       [](const fs::path& ws) {
         fs::resize_file(ws / "sparse/0/images.bin", fs::file_size(ws / "sparse/0/images.bin") - 9);
       }},
      {"unknown camera model", "no camera model",
       [](const fs::path& ws) {
         std::fstream file(ws / "sparse/0/cameras.bin", std::ios::in | std::ios::out | std::ios::binary);
         file.seekp(8 + 4);
         const int model_id = 99;
         file.write(reinterpret_cast<const char*>(&model_id), sizeof(model_id));
       }},
      {"unknown camera model name in cameras.txt", "no camera model named 'PINHOLE_99'",
       [](const fs::path& ws) { RewriteCamerasText(ws / "sparse/0", [](std::string* line) {
           const size_t model = line->find(' ') + 1;
           line->replace(model, line->find(' ', model) - model, "PINHOLE_99");
         }); }},
      {"a parameter missing in cameras.txt", "parameters, not",
       [](const fs::path& ws) { RewriteCamerasText(ws / "sparse/0", [](std::string* line) {
           line->erase(line->rfind(' '));
         }); }},
  };
  std::vector<BadInputCase> cases;
  for (const auto& [what, expected, damage] : damages) {
    for (const std::string& command : ModelReadingCommands()) cases.push_back({what, command, expected, damage});
  }
  Expect(cases);
}

TEST_F(BadInput, DatabasesThatAreMissingOrNotColmapAreRefusedUntouched) {
  const std::vector<std::tuple<std::string, std::string, std::function<void(const fs::path&)>>> damages = {
      {"missing database", "does not exist", [](const fs::path& ws) { fs::remove(ws / "database.db"); }},
      {"empty file", "not a COLMAP database", [](const fs::path& ws) { WriteBytes(ws / "database.db", ""); }},
      {"random file", "not an SQLite database",
       [](const fs::path& ws) { WriteBytes(ws / "database.db", RandomBytes(8192)); }},
      {"foreign SQLite file", "not a COLMAP database",
       [](const fs::path& ws) {
         fs::remove(ws / "database.db");
         ExecuteSql(ws / "database.db", "CREATE TABLE images (id INTEGER); INSERT INTO images VALUES (1);");
       }},
  };
  std::vector<std::string> commands = ModelReadingCommands();
  commands.back() += " --BundleAdjustment.use_rotation_priors 1 --database_path {db}";
  commands.push_back("rotation_prior_exporter --database_path {db} --output_path {ws}/exported");
  commands.push_back("rotation_prior_importer --database_path {db} --input_path {ws}/priors");
  std::vector<BadInputCase> cases;
  for (const auto& [what, expected, damage] : damages) {
    for (const std::string& command : commands) cases.push_back({what, command, expected, damage});
  }
  Expect(cases);
}

TEST_F(BadInput, PriorRowsThatAreNotValidAreRefusedByEveryReader) {
  const std::vector<std::tuple<std::string, std::string, std::string>> rows = {
      {"pair_id disagrees with the image ids", "disagrees",
       PriorRow(PairId(1, 3), 1, 2, "1, 0, 0, 0", "0.1, NULL, 'x'")},
      {"zero quaternion", "is not valid", PriorRow(PairId(1, 2), 1, 2, "0, 0, 0, 0", "0.1, NULL, 'x'")},
      {"negative sigma", "is not valid", PriorRow(PairId(1, 2), 1, 2, "1, 0, 0, 0", "-0.1, NULL, 'x'")},
      {"covariance of 5 bytes", "covariance", PriorRow(PairId(1, 2), 1, 2, "1, 0, 0, 0", "NULL, x'0102030405', 'x'")},
      {"image that is not in the database", "not in the database",
       PriorRow(PairId(1, 99), 1, 99, "1, 0, 0, 0", "0.1, NULL, 'x'")},
  };
  const std::vector<std::string> commands = {
      "rotation_averager --database_path {db} --input_path {models} --output_path {ws}/averaged",
      "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {ws}/bridged",
      "rotation_prior_exporter --database_path {db} --output_path {ws}/exported",
      "bundle_adjuster --input_path {model} --output_path {ws}/images --BundleAdjustment.use_rotation_priors 1 "
      "--database_path {db}"};
  std::vector<BadInputCase> cases;
  for (const auto& [what, expected, sql] : rows) {
    const auto damage = [sql = sql](const fs::path& ws) {
      ExecuteSql(ws / "database.db", "PRAGMA foreign_keys=OFF; PRAGMA ignore_check_constraints=ON; " + sql);
    };
    for (const std::string& command : commands) cases.push_back({what, command, expected, damage});
  }
  Expect(cases);
}

TEST_F(BadInput, AnOutputThatNamesAnInputIsRefused) {
  Expect({
      {"pair list over the database", "prior_pair_selector --database_path {db} --output_path {db}",
       "is or holds the input"},
      {"report over the database", "view_graph_analyzer --database_path {db} --output_path {db}",
       "is or holds the input"},
      {"rotations into the models",
       "rotation_averager --database_path {db} --input_path {models} --output_path {models}", "is or holds the input"},
      {"bridged model into the models",
       "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {models}",
       "is or holds the input"},
      {"bridged model over the workspace",
       "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {ws}",
       "is or holds the input"},
      {"export over the database", "rotation_prior_exporter --database_path {db} --output_path {db}", "not a folder"},
      {"estimate over an image",
       "rotation_estimator --image_path1 {images}/a.png --image_path2 {images}/b.png --output_path {images}/a.png",
       "is or holds the input"},
      {"attention map over an image",
       "attention_map_renderer --image_path1 {images}/a.png --image_path2 {images}/b.png --output_path "
       "{images}/b.png",
       "is or holds the input"},
  });
}

TEST_F(BadInput, BadNumbersAreRefusedBeforeWork) {
  const std::string ba = "bundle_adjuster --input_path {model} --output_path {ws}/images ";
  const std::string averager = "rotation_averager --database_path {db} --input_path {models} --output_path {ws}/r ";
  const std::string selector = "prior_pair_selector --database_path {db} --input_path {models} --output_path {ws}/p ";
  const std::string generator = "panorama_pair_generator --input_path {images} --output_path {ws}/pairs --split val ";
  Expect({
      {"loss scale 0", ba + "--BundleAdjustment.rotation_prior_loss_scale 0", "rotation_prior_loss_scale"},
      {"loss scale nan", ba + "--BundleAdjustment.rotation_prior_loss_scale nan", "rotation_prior_loss_scale"},
      {"bridger loss scale nan",
       "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {ws}/b "
       "--BundleAdjustment.rotation_prior_loss_scale nan",
       "rotation_prior_loss_scale"},
      {"edge error nan", averager + "--RotationAveraging.max_edge_error_deg nan", "max_edge_error_deg"},
      {"negative pair count", selector + "--PriorPairs.max_pairs -1", "max_pairs"},
      {"negative inliers", selector + "--PriorPairs.min_num_inliers -3", "min_num_inliers"},
      {"field of view 0", generator + "--fov_deg 0", "fov_deg"},
      {"field of view nan", generator + "--fov_deg nan", "fov_deg"},
      {"field of view 1e9", generator + "--fov_deg 1e9", "fov_deg"},
      {"steps -5", "rotation_model_trainer --train_manifest {ws}/m.csv --output_path {ws}/w.pt --steps -5", "steps"},
      {"batch 0", "rotation_model_trainer --train_manifest {ws}/m.csv --output_path {ws}/w.pt --batch_size 0",
       "batch_size"},
      {"batch -1", "rotation_model_trainer --train_manifest {ws}/m.csv --output_path {ws}/w.pt --batch_size -1",
       "batch_size"},
  });
}

TEST_F(BadInput, WeightsThatCannotAverageAreRefusedBeforeWork) {
  const auto two_weights_files = [](const fs::path& ws) {
    for (const char* name : {"a.pt", "b.pt"}) {
      fs::copy_file(ResolveWeightsPath(""), ws / name);
      fs::copy_file(SidecarPath(ResolveWeightsPath("")), SidecarPath((ws / name).string()));
    }
  };
  const std::string averager = "rotation_model_averager --input_paths {ws}/a.pt,{ws}/b.pt ";
  Expect({{"fractions not numbers", averager + "--fractions half,half --output_path {ws}/c.pt",
           "'half' is not a number", two_weights_files},
          {"fractions not summing to 1", averager + "--fractions 0.5,0.6 --output_path {ws}/c.pt", "sum to 1.1",
           two_weights_files},
          {"one fraction for two files", averager + "--fractions 1 --output_path {ws}/c.pt", "1 fractions for 2",
           two_weights_files},
          {"output is an input", averager + "--output_path {ws}/b.pt", "one of the inputs", two_weights_files},
          {"missing input", averager + "--output_path {ws}/c.pt", "b.pt",
           [&](const fs::path& ws) {
             two_weights_files(ws);
             fs::remove(ws / "b.pt");
           }},
          {"other network", averager + "--output_path {ws}/c.pt", "b.pt",
           [&](const fs::path& ws) {
             two_weights_files(ws);
             fs::copy_file(ResolveWeightsPath("", "densecorrvol_compact.pt"), ws / "b.pt",
                           fs::copy_options::overwrite_existing);
             fs::copy_file(SidecarPath(ResolveWeightsPath("", "densecorrvol_compact.pt")), ws / "b.pt.json",
                           fs::copy_options::overwrite_existing);
           }}});
}

TEST_F(BadInput, MissingOrEmptyImageFoldersAreRefusedBeforeWork) {
  Expect({{"empty image folder", "bridged_reconstructor --image_path {ws}/empty --workspace_path {ws}/new",
           "at least two images", [](const fs::path& ws) { fs::create_directories(ws / "empty"); }},
          {"missing image folder",
           "model_bridger --database_path {db} --image_path {ws}/none --input_path {models} --output_path {ws}/b",
           "none: no such image folder"},
          {"truncated JPEG", "rotation_estimator --image_path1 {images}/cut.jpg --image_path2 {images}/a.png",
           "truncated JPEG", [](const fs::path& ws) {
             const cv::Mat image = cv::imread((ws / "images" / "a.png").string());
             cv::imwrite((ws / "images" / "cut.jpg").string(), image);
             fs::resize_file(ws / "images" / "cut.jpg", fs::file_size(ws / "images" / "cut.jpg") / 2);
           }}});
}

// Without a sparse model the bridger could only put every camera at one centre: refused when COLMAP's
// verification saw baseline (here every verified pair CALIBRATED), as after a mapper that failed.
TEST_F(BadInput, NoSparseModelOfASceneWithBaselineIsRefused) {
  const auto no_model_and_pairs_with_baseline = [](const fs::path& ws) {
    fs::remove_all(ws / "sparse" / "0");
    for (const auto& [id1, id2] : {std::pair{1, 2}, {1, 3}, {2, 3}}) {
      ExecuteSql(ws / "database.db",
                 "INSERT INTO two_view_geometries (pair_id, rows, cols, data, config, F, E, H) VALUES (" +
                     std::to_string(PairId(id1, id2)) +
                     ", 40, 2, zeroblob(320), 2, zeroblob(72), zeroblob(72), zeroblob(72));");
    }
  };
  Expect({{"no model, calibrated pairs",
           "model_bridger --database_path {db} --image_path {images} --input_path {models} --output_path {ws}/b",
           "only 0 of the 3 verified pairs", no_model_and_pairs_with_baseline}});
}

// The commands that only read the database open it read-only: a database written by stock COLMAP (no
// rotation_priors table) keeps every byte, gets no table, and no -wal or -shm file is left beside it.
TEST_F(BadInput, ReadingCommandsLeaveAStockDatabaseByteForByte) {
  const fs::path ws = folder_ / "read_only";
  fs::copy(template_, ws, fs::copy_options::recursive);
  const std::string database = (ws / "database.db").string();
  ExecuteSql(database, "DROP TABLE rotation_priors;");
  const std::string digest = FileDigest(database);
  for (const std::string& arguments :
       {"view_graph_analyzer --database_path " + database + " --input_path " + (ws / "sparse").string() +
            " --output_path " + (ws / "report.json").string(),
        "prior_pair_selector --database_path " + database + " --input_path " + (ws / "sparse").string() +
            " --output_path " + (ws / "pairs.txt").string(),
        "rotation_averager --database_path " + database + " --input_path " + (ws / "sparse").string() +
            " --output_path " + (ws / "averaged").string(),
        "rotation_prior_exporter --database_path " + database + " --output_path " + (ws / "exported").string()}) {
    const testing::CommandResult run = testing::RunCommand(testing::ColmapExtended() + " " + arguments);
    EXPECT_EQ(run.exit_code, 0) << arguments << "\n" << run.output;
    EXPECT_EQ(FileDigest(database), digest) << arguments;
    EXPECT_FALSE(fs::exists(database + "-wal") || fs::exists(database + "-shm")) << arguments;
  }
}

}  // namespace
}  // namespace colmapx
