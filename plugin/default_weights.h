// The weights every model command uses when --weights is not given (shipped in the repository).
#pragma once

#include <string>

namespace colmapx {

// --weights if given, else the shipped default; throws std::runtime_error when neither exists.
std::string ResolveWeightsPath(const std::string& weights_option);

}  // namespace colmapx
