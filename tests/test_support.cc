#include "tests/test_support.h"

#include <array>
#include <cstdio>
#include <stdexcept>
#include <fstream>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "base/database.h"

namespace colmapx::testing {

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

CommandResult ExtractAndMatchScene(const std::filesystem::path& scene, const std::string& database_path) {
  const nlohmann::json info = nlohmann::json::parse(std::ifstream(scene / "scene.json"));
  CommandResult result = RunCommand(ColmapExtended() + " feature_extractor --database_path " + database_path +
                                    " --image_path " + (scene / "images").string() +
                                    " --ImageReader.single_camera 1 --ImageReader.camera_model PINHOLE"
                                    " --ImageReader.camera_params " + info["camera_params"].get<std::string>() +
                                    " --SiftExtraction.use_gpu 0");
  if (result.exit_code != 0) return result;
  return RunCommand(ColmapExtended() + " exhaustive_matcher --database_path " + database_path +
                    " --SiftMatching.use_gpu 0");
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
std::filesystem::path SceneFolder(const std::string& scene) {
  return std::filesystem::path(COLMAPX_SCENES) / scene;
}

std::filesystem::path RoomTurnWorkspace() {
  return std::filesystem::path(COLMAPX_TEST_SCRATCH) / "room_turn_workspace";
}

}  // namespace colmapx::testing
