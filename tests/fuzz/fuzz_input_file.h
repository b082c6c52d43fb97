// The fuzzer's bytes as a file, for parsers that take a path: one file per process, rewritten per input.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace colmapx {

inline std::string FuzzInputFile(const uint8_t* data, size_t size, const std::string& name) {
  static const std::filesystem::path folder = [] {
    const std::filesystem::path path = "/tmp/colmapx_fuzz_" + std::to_string(getpid());
    std::filesystem::create_directories(path);
    return path;
  }();
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

}  // namespace colmapx
