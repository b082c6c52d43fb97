#include "common/text_file.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace colmapx {

std::string ReadWholeFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot read");
  std::ostringstream contents;
  contents << file.rdbuf();
  return contents.str();
}

}  // namespace colmapx
