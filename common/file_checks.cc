#include "common/file_checks.h"

#include <filesystem>
#include <stdexcept>

namespace colmapx {

void RequireExistingDatabase(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": database does not exist");
}

}  // namespace colmapx
