// The weights every model command uses when --weights is not given (shipped in the repository).
#pragma once

#include <string>

namespace colmapx {

// --weights if given, else the shipped file of that name in model/weights/ (compact.pt: the rotation
// network; densecorrvol_compact.pt: the DenseCorrVol baseline); throws std::runtime_error when neither exists.
std::string ResolveWeightsPath(const std::string& weights_option, const std::string& shipped_name = "compact.pt");

}  // namespace colmapx
