// A whole file's contents, for the readers of small text and JSON files.
#pragma once

#include <string>

namespace colmapx {

// Throws std::runtime_error "PATH: cannot read" when the file cannot be opened.
std::string ReadWholeFile(const std::string& path);

}  // namespace colmapx
