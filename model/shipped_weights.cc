#include "model/shipped_weights.h"

#include <filesystem>
#include <stdexcept>

namespace colmapx {

std::string ResolveWeightsPath(const std::string& weights_option, const std::string& shipped_name) {
  if (!weights_option.empty()) return weights_option;
  const std::string shipped = (std::filesystem::path(COLMAPX_WEIGHTS_FOLDER) / shipped_name).string();
  if (!std::filesystem::is_regular_file(shipped)) {
    throw std::runtime_error("no --weights given and the default weights " + shipped + " do not exist");
  }
  return shipped;
}

}  // namespace colmapx
