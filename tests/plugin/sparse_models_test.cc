// Finding and reading the sparse models mapper writes: numeric folder order, a model folder given
// directly, and models that do not belong to the database refused.
#include <fstream>

#include <gtest/gtest.h>

#include "plugin/sfm/sparse_models.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

TEST(SparseModels, FoldersInMappersNumericOrderOrTheModelItself) {
  const fs::path folder = testing::ScratchFolder("sparse_models_order");
  for (const char* name : {"10", "2", "0", "1"}) {
    testing::WriteTextModelWithoutPoints(folder / name, {{1, "a.png"}});
  }
  fs::create_directories(folder / "not_a_model");
  std::ofstream(folder / "notes.txt") << "a user's file\n";
  std::vector<std::string> names;
  for (const fs::path& model : FindModelFolders(folder)) names.push_back(model.filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"0", "1", "2", "10"}));
  EXPECT_EQ(FindModelFolders(folder / "2"), (std::vector<fs::path>{folder / "2"}));
  EXPECT_TRUE(FindModelFolders(folder / "not_a_model").empty());
  testing::ExpectErrorMentions([&] { FindModelFolders(folder / "missing"); }, {"missing", "not a folder"});
}

TEST(SparseModels, ModelsAreCheckedAgainstTheirDatabase) {
  const fs::path folder = testing::ScratchFolder("sparse_models_database");
  const std::string database_path = (folder / "database.db").string();
  testing::MakeDatabaseWithImages(database_path, {"a.png", "b.png"});
  testing::WriteTextModelWithoutPoints(folder / "sparse" / "0", {{2, "b.png"}, {1, "a.png"}});
  testing::WriteTextModelWithoutPoints(folder / "sparse" / "1", {{1, "b.png"}});
  const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path);
  EXPECT_EQ(names, (std::map<ImageId, std::string>{{1, "a.png"}, {2, "b.png"}}));
  const SparseModel model = ReadModelOfDatabase(folder / "sparse" / "0", names, database_path);
  EXPECT_EQ(model.registered_image_ids, (std::vector<ImageId>{1, 2}));
  testing::ExpectErrorMentions([&] { ReadModelOfDatabase(folder / "sparse" / "1", names, database_path); },
                               {"belongs to another database"});
  testing::ExpectErrorMentions([&] { ReadDatabaseImageNames((folder / "none.db").string()); },
                               {"none.db", "database does not exist"});
  EXPECT_FALSE(fs::exists(folder / "none.db"));
}

}  // namespace
}  // namespace colmapx
