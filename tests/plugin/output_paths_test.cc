// An output path that names an input is refused before any work, and the input is left as it was.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/file_digest.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

TEST(OutputPaths, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const fs::path folder = testing::ScratchFolder("output_paths");
  const std::string database = (folder / "database.db").string(), image = (folder / "a.png").string();
  testing::MakeDatabaseWithImages(database, {"a.png", "b.png"});
  std::ofstream(image) << "not really a PNG, and not to be replaced\n";
  const std::string database_digest = FileDigest(database), image_digest = FileDigest(image);
  for (const std::string& arguments :
       {"prior_pair_selector --database_path " + database + " --output_path " + database,
        "view_graph_analyzer --database_path " + database + " --output_path " + database,
        "rotation_estimator --image_path1 " + image + " --image_path2 " + image + " --output_path " + image,
        "attention_map_renderer --image_path1 " + image + " --image_path2 " + image + " --output_path " + image}) {
    const testing::CommandResult run = testing::RunCommand(testing::ColmapExtended() + " " + arguments);
    EXPECT_NE(run.exit_code, 0) << arguments << "\n" << run.output;
    EXPECT_NE(run.output.find("is or holds the input"), std::string::npos) << arguments << "\n" << run.output;
  }
  EXPECT_EQ(FileDigest(database), database_digest);
  EXPECT_EQ(FileDigest(image), image_digest);
}

}  // namespace
}  // namespace colmapx
