#include "common/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

namespace colmapx {

namespace fs = std::filesystem;

std::string TemporaryPathBeside(const std::string& path) {
  return path + ".partial-" + std::to_string(::getpid()) + fs::path(path).extension().string();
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
