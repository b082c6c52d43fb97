#include "common/file_digest.h"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace colmapx {
namespace {

constexpr uint64_t kFnvOffsetBasis = 1469598103934665603ull;

uint64_t AddToFnv1a(uint64_t hash, const char* bytes, size_t size) {
  for (size_t k = 0; k < size; ++k) hash = (hash ^ static_cast<unsigned char>(bytes[k])) * 1099511628211ull;
  return hash;
}

std::string Hex(uint64_t hash) {
  std::ostringstream out;
  out << std::hex << std::setw(16) << std::setfill('0') << hash;
  return out.str();
}

}  // namespace

std::string FileDigest(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error(path + ": cannot read");
  uint64_t hash = kFnvOffsetBasis;
  char buffer[1 << 16];
  while (stream.read(buffer, sizeof(buffer)) || stream.gcount() > 0) {
    hash = AddToFnv1a(hash, buffer, static_cast<size_t>(stream.gcount()));
  }
  return Hex(hash);
}

std::string StringDigest(const std::string& bytes) {
  return Hex(AddToFnv1a(kFnvOffsetBasis, bytes.data(), bytes.size()));
}

}  // namespace colmapx
