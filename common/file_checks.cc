#include "common/file_checks.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace colmapx {

namespace fs = std::filesystem;

void RequireExistingDatabase(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path + ": database does not exist");
}

namespace {

// Whether all of a's components start b: a is b or a folder above it.
bool IsOrHolds(const fs::path& a, const fs::path& b) {
  return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).first == a.end();
}

}  // namespace

void RequireOutputApartFromInputs(const std::string& output_path, const std::vector<std::string>& input_paths) {
  for (const std::string& input_path : input_paths) {
    if (!input_path.empty() && IsOrHolds(fs::weakly_canonical(output_path), fs::weakly_canonical(input_path))) {
      throw std::invalid_argument("output " + output_path + " is or holds the input " + input_path +
                                  "; give an output apart from the inputs");
    }
  }
}

void RequireOutputOutside(const std::string& output_path, const std::string& input_folder) {
  if (!input_folder.empty() && IsOrHolds(fs::weakly_canonical(input_folder), fs::weakly_canonical(output_path))) {
    throw std::invalid_argument("output " + output_path + " lies inside the input folder " + input_folder +
                                "; give an output outside it");
  }
}

void RequireFolderOrAbsent(const std::string& path) {
  if (fs::exists(path) && !fs::is_directory(path)) throw std::runtime_error(path + ": exists and is not a folder");
}

void RequireReplaceableOutputFolder(const std::string& folder, const std::vector<std::string>& replaceable) {
  RequireFolderOrAbsent(folder);
  if (!fs::exists(folder)) return;
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (!entry.is_regular_file() || std::find(replaceable.begin(), replaceable.end(), name) == replaceable.end()) {
      throw std::runtime_error(folder + ": exists and holds " + name +
                               ", which this command did not write; give a new or empty folder");
    }
  }
}

}  // namespace colmapx
