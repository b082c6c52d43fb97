// Helpers shared by the tests: running the real executables and scratch folders.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace colmapx::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs a shell command headless (QT_QPA_PLATFORM=offscreen) and captures its output.
CommandResult RunCommand(const std::string& command);

// Runs feature_extractor (one PINHOLE camera with the rendered scene's intrinsics) and exhaustive_matcher
// through colmap-extended, on the CPU. Returns the first failing command's result, else a success.
CommandResult ExtractAndMatchScene(const std::filesystem::path& scene, const std::string& database_path);

// Creates a database with one PINHOLE camera and images of these names, in this order (ids 1, 2, ...).
void MakeDatabaseWithImages(const std::string& path, const std::vector<std::string>& names);

// A fresh folder under the build tree's test scratch space, removed first if it exists.
std::filesystem::path ScratchFolder(const std::string& name);

// The executables under test, from compile definitions.
std::string ColmapExtended();   // ours
std::string DebianColmap();     // the stock Debian binary, an independent reader
std::filesystem::path SceneFolder(const std::string& scene);  // rendered by the scene fixtures
// The COLMAP workspace (database.db, sparse/) that the room_turn reconstruction test leaves behind for the
// tests that need a real database (CTest fixture room_turn_workspace). Read it; copy before writing.
std::filesystem::path RoomTurnWorkspace();

}  // namespace colmapx::testing
