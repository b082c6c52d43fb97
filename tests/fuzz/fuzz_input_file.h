// The fuzzer's bytes as a file, for parsers that take a path: one file per process, rewritten per input.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>

#include <unistd.h>

namespace colmapx {

inline std::string FuzzInputFile(const uint8_t* data, size_t size, const std::string& name) {
  const std::string folder = "/tmp/colmapx_fuzz_" + std::to_string(getpid());
  std::system(("mkdir -p " + folder).c_str());
  const std::string path = folder + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return path;
}

}  // namespace colmapx
