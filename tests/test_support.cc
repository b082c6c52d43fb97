#include "tests/test_support.h"

#include <array>
#include <cstdio>
#include <stdexcept>
#include <sys/wait.h>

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
