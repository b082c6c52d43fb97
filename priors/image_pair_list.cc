#include "priors/image_pair_list.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace colmapx {

std::vector<std::pair<std::string, std::string>> ReadImagePairList(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot read the pair list");
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string line;
  for (int number = 1; std::getline(stream, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name1, name2;
    if (!(fields >> name1 >> name2)) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": expected NAME1 NAME2");
    }
    pairs.emplace_back(name1, name2);
  }
  return pairs;
}

}  // namespace colmapx
