#include "tests/support/test_support.h"

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/database.h"
#include "common/file_digest.h"
#include "common/rotation_conventions.h"

namespace colmapx::testing {

void ExpectErrorMentions(const std::function<void()>& action, const std::vector<std::string>& words) {
  try {
    action();
    ADD_FAILURE() << "no error";
  } catch (const std::exception& error) {
    for (const std::string& word : words) {
      EXPECT_NE(std::string(error.what()).find(word), std::string::npos) << error.what();
    }
  }
}

std::map<std::string, std::string> FolderDigests(const std::filesystem::path& folder) {
  std::map<std::string, std::string> digests;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(folder)) {
    digests[entry.path().string()] = entry.is_regular_file() ? FileDigest(entry.path().string()) : "folder";
  }
  return digests;
}

std::vector<std::string> EntriesStartingWith(const std::filesystem::path& folder, const std::string& prefix) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  return names;
}

CommandResult RunCommand(const std::string& command) {
  CommandResult result;
  const std::string full = "QT_QPA_PLATFORM=offscreen " + command + " 2>&1";
  FILE* pipe = popen(full.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run: " + command);
  std::array<char, 4096> buffer;
  size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

StockReconstruction RunStockReconstruction(const std::filesystem::path& scene, const std::filesystem::path& workspace) {
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));
  const std::string database = (workspace / "database.db").string();
  const std::string images = (scene / "images").string();
  StockReconstruction result;
  result.features =
      RunCommand(ColmapExtended() + " feature_extractor --database_path " + database + " --image_path " + images +
                 " --ImageReader.single_camera 1 --ImageReader.camera_model PINHOLE"
                 " --ImageReader.camera_params " +
                 info["camera_params"].get<std::string>() + " --SiftExtraction.use_gpu 0");
  if (result.features.exit_code != 0) return result;
  result.features =
      RunCommand(ColmapExtended() + " exhaustive_matcher --database_path " + database + " --SiftMatching.use_gpu 0");
  if (result.features.exit_code != 0) return result;
  std::filesystem::create_directories(workspace / "sparse");
  result.mapping = RunCommand(ColmapExtended() + " mapper --database_path " + database + " --image_path " + images +
                              " --output_path " + (workspace / "sparse").string());
  return result;
}

void WriteTextModelWithoutPoints(const std::filesystem::path& folder,
                                 const std::vector<std::pair<int, std::string>>& ids_and_names) {
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "cameras.txt") << "1 PINHOLE 640 480 500 500 320 240\n";
  std::ofstream out(folder / "images.txt");
  for (const auto& [id, name] : ids_and_names) out << id << " 1 0 0 0 0 0 " << id << " 1 " << name << "\n\n";
  std::ofstream(folder / "points3D.txt") << "";
}

std::vector<std::string> ReadDataLines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

std::map<std::string, AveragedRotation> ReadAveragedRotations(const std::filesystem::path& path) {
  std::map<std::string, AveragedRotation> rotations;
  for (const std::string& line : ReadDataLines(path)) {
    std::istringstream fields(line);
    int id;
    QuaternionWxyz q;
    AveragedRotation rotation;
    std::string name;
    fields >> id >> q(0) >> q(1) >> q(2) >> q(3) >> rotation.component >> name;
    rotation.cam_from_world = RotationMatrixFromQuaternion(q);
    rotations[name] = rotation;
  }
  return rotations;
}

void MakeDatabaseWithImages(const std::string& path, const std::vector<std::string>& names) {
  colmap::Database database(path);
  colmap::Camera camera;
  camera.InitializeWithName("PINHOLE", 500.0, 640, 480);
  const colmap::camera_t camera_id = database.WriteCamera(camera);
  for (const std::string& name : names) {
    colmap::Image image;
    image.SetName(name);
    image.SetCameraId(camera_id);
    database.WriteImage(image);
  }
}

std::filesystem::path ScratchFolder(const std::string& name) {
  const std::filesystem::path folder = std::filesystem::path(COLMAPX_TEST_SCRATCH) / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

std::string ColmapExtended() { return COLMAPX_BINARY; }
std::string DebianColmap() { return COLMAPX_DEBIAN_COLMAP; }
std::filesystem::path SceneFolder(const std::string& scene) { return std::filesystem::path(COLMAPX_SCENES) / scene; }

std::filesystem::path RoomTurnWorkspace() {
  return std::filesystem::path(COLMAPX_TEST_SCRATCH) / "room_turn_workspace";
}

std::filesystem::path DataPackagesFolder() {
  const char* cache = std::getenv("COLMAP_EXTENDED_CACHE");
  return std::filesystem::path(cache != nullptr ? cache : "/var/cache/colmap-extended") / "texture-packages";
}

}  // namespace colmapx::testing
