// Atomic writes: the target holds the old or the whole new contents, and no temporary is left behind.
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "common/atomic_file.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

std::string Contents(const fs::path& path) {
  std::ifstream stream(path);
  std::ostringstream contents;
  contents << stream.rdbuf();
  return contents.str();
}

TEST(AtomicFile, ReplacesTheTargetAndLeavesNoTemporary) {
  const fs::path folder = testing::ScratchFolder("atomic_file");
  const std::string path = (folder / "table.csv").string();
  WriteFileAtomically(path, "old\n");
  WriteFileAtomically(path, "new\n");
  EXPECT_EQ(Contents(path), "new\n");
  EXPECT_EQ(testing::EntriesStartingWith(folder, "table.csv."), std::vector<std::string>());
}

TEST(AtomicFile, AFailingWriterKeepsTheOldContents) {
  const fs::path folder = testing::ScratchFolder("atomic_file_failure");
  const std::string path = (folder / "weights.pt").string();
  WriteFileAtomically(path, "old\n");
  EXPECT_THROW(WriteThroughTemporary(path,
                                     [](const std::string& temporary) {
                                       std::ofstream(temporary) << "half";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(Contents(path), "old\n");
  EXPECT_EQ(testing::EntriesStartingWith(folder, "weights.pt."), std::vector<std::string>());
  testing::ExpectErrorMentions([&] { WriteFileAtomically((folder / "no_folder" / "x.txt").string(), "x"); },
                               {"x.txt", "cannot write"});
}

TEST(AtomicFile, TemporaryKeepsTheExtensionForFormatPickingWriters) {
  const std::string temporary = TemporaryPathBeside("/data/crop.png");
  EXPECT_EQ(fs::path(temporary).parent_path(), fs::path("/data"));
  EXPECT_EQ(fs::path(temporary).extension(), ".png");
  EXPECT_EQ(fs::path(temporary).filename().string().rfind("crop.png.partial-", 0), 0u);
}

TEST(AtomicFile, TemporariesOfEndedProcessesAreRemovedOthersKept) {
  const fs::path folder = testing::ScratchFolder("atomic_file_stale");
  const pid_t ended = fork();
  if (ended == 0) _exit(0);
  waitpid(ended, nullptr, 0);
  const std::string output = (folder / "bridged").string();
  for (const std::string name :
       {"bridged.partial-" + std::to_string(ended), std::string("bridged.partial-1"), "bridged.partial-" + std::to_string(getpid()),
        "other.partial-" + std::to_string(ended)}) {
    fs::create_directories(folder / name / "inside");
  }
  RemoveTemporariesOfEndedProcesses(output);
  EXPECT_EQ(testing::EntriesStartingWith(folder, "bridged.partial-").size(), 2u);  // pid 1 and this process
  EXPECT_FALSE(fs::exists(folder / ("bridged.partial-" + std::to_string(ended))));
  EXPECT_TRUE(fs::exists(folder / ("other.partial-" + std::to_string(ended))));  // another target's
}

}  // namespace
}  // namespace colmapx
