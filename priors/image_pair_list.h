// Image pair lists: "NAME1 NAME2" per line, '#' comments, as COLMAP's matches_importer reads them and
// prior_pair_selector writes them.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace colmapx {

// Throws std::runtime_error naming the file (and line) that cannot be read or has a line without two names.
std::vector<std::pair<std::string, std::string>> ReadImagePairList(const std::string& path);

}  // namespace colmapx
