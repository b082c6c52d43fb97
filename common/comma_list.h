// Comma-separated option values (--train_manifest A,B, --baselines sift,identity, --input_paths A,B).
#pragma once

#include <string>
#include <vector>

namespace colmapx {

// The fields between commas, in order; "" gives none, "a,,b" an empty middle field.
std::vector<std::string> SplitCommas(const std::string& text);

// The fields parsed as numbers; throws std::invalid_argument naming `option` and the field that is not one.
std::vector<double> ParseCommaSeparatedNumbers(const std::string& option, const std::string& text);

}  // namespace colmapx
