#include "common/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <signal.h>
#include <unistd.h>

#include <cerrno>

namespace colmapx {

namespace fs = std::filesystem;

std::string TemporaryPathBeside(const std::string& path) {
  return path + ".partial-" + std::to_string(::getpid()) + fs::path(path).extension().string();
}

void RemoveTemporariesOfEndedProcesses(const std::string& path) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string prefix = target.filename().string() + ".partial-";
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t digits = rest.find_first_not_of("0123456789");
    if (digits == 0) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(rest.substr(0, digits)));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(entry.path(), error);
  }
}

void WriteThroughTemporary(const std::string& path, const std::function<void(const std::string&)>& write) {
  const std::string temporary = TemporaryPathBeside(path);
  std::error_code ignored;
  try {
    write(temporary);
  } catch (...) {
    fs::remove_all(temporary, ignored);
    throw;
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove_all(temporary, ignored);
    throw std::runtime_error(path + ": cannot write (" + error.message() + ")");
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  WriteThroughTemporary(path, [&](const std::string& temporary) {
    std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
    file << contents;
    file.close();
    if (!file) throw std::runtime_error(path + ": cannot write");
  });
}

}  // namespace colmapx
