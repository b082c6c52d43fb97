// Writes a file so that readers see either the old file or the whole new one: a temporary file beside
// the target, then a rename.
#pragma once

#include <string>

namespace colmapx {

// Throws std::runtime_error naming the path when it cannot write.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace colmapx
