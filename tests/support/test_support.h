// Helpers shared by the tests: running the real executables and scratch folders.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace colmapx::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Expects `action` to throw an exception whose message contains every one of `words`.
void ExpectErrorMentions(const std::function<void()>& action, const std::vector<std::string>& words);

// Every path under `folder` with its file's digest ("folder" for folders): equal snapshots before and after
// a command mean it changed nothing there.
std::map<std::string, std::string> FolderDigests(const std::filesystem::path& folder);

// The entries of `folder` whose names start with `prefix` (e.g. an output's leftover temporaries).
std::vector<std::string> EntriesStartingWith(const std::filesystem::path& folder, const std::string& prefix);

// Runs a shell command headless (QT_QPA_PLATFORM=offscreen) and captures its output.
CommandResult RunCommand(const std::string& command);

struct StockReconstruction {
  CommandResult features;  // feature_extractor, then exhaustive_matcher: the first failing one, else the last
  CommandResult mapping;   // mapper (not run when the features failed)
};

// The stock pipeline through colmap-extended on the CPU, on a rendered scene: one PINHOLE camera with the
// scene's intrinsics, exhaustive matching, mapper into workspace/sparse (database: workspace/database.db).
StockReconstruction RunStockReconstruction(const std::filesystem::path& scene, const std::filesystem::path& workspace);

// Writes a sparse model in COLMAP's text format with identity poses and no points.
void WriteTextModelWithoutPoints(const std::filesystem::path& folder,
                                 const std::vector<std::pair<int, std::string>>& ids_and_names);

// The lines of a text file that are neither empty nor comments (#).
std::vector<std::string> ReadDataLines(const std::filesystem::path& path);

// rotations.txt of rotation_averager, by image name.
struct AveragedRotation {
  Eigen::Matrix3d cam_from_world;
  int component = -1;
};
std::map<std::string, AveragedRotation> ReadAveragedRotations(const std::filesystem::path& path);

// Creates a database with one PINHOLE camera and images of these names, in this order (ids 1, 2, ...).
void MakeDatabaseWithImages(const std::string& path, const std::vector<std::string>& names);

// A fresh folder under the build tree's test scratch space, removed first if it exists.
std::filesystem::path ScratchFolder(const std::string& name);

// The executables under test, from compile definitions.
std::string ColmapExtended();                                 // ours
std::string DebianColmap();                                   // the stock Debian binary, an independent reader
std::filesystem::path SceneFolder(const std::string& scene);  // rendered by the scene fixtures
// Where scripts/install_deps.sh unpacks data packages (texture-packages/ under $COLMAP_EXTENDED_CACHE,
// default /var/cache/colmap-extended).
std::filesystem::path DataPackagesFolder();
// The COLMAP workspace (database.db, sparse/) that the room_turn reconstruction test leaves behind for the
// tests that need a real database (CTest fixture room_turn_workspace). Read it; copy before writing.
std::filesystem::path RoomTurnWorkspace();

}  // namespace colmapx::testing
