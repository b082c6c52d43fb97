// A short content digest of a file or a string, to record which weights, manifests or inputs a result came from.
#pragma once

#include <string>

namespace colmapx {

// 64-bit FNV-1a of the file's bytes as 16 hex digits. Throws std::runtime_error naming an unreadable file.
std::string FileDigest(const std::string& path);

// The same digest of a string's bytes.
std::string StringDigest(const std::string& bytes);

}  // namespace colmapx
