// Checks of a user's paths made before any work starts, with one wording for each problem.
#pragma once

#include <string>
#include <vector>

namespace colmapx {

// Throws std::runtime_error "PATH: no such database" unless `path` is a regular file: opening a missing
// database with SQLite would create an empty one.
void RequireExistingDatabase(const std::string& path);

// Throws std::invalid_argument naming both paths when the output path is one of the inputs or a folder that
// holds one (writing it would replace the user's input).
void RequireOutputApartFromInputs(const std::string& output_path, const std::vector<std::string>& input_paths);

// Throws std::invalid_argument naming both paths when the output lies inside (or is) the input folder: for
// folders whose every entry is read as input, such as a folder of sparse models.
void RequireOutputOutside(const std::string& output_path, const std::string& input_folder);

// Throws std::runtime_error "PATH: exists and is not a folder" when `path` names something other than a
// folder; an absent path is fine (the command creates it).
void RequireFolderOrAbsent(const std::string& path);

// Throws std::runtime_error when `folder` exists and holds anything but files named in `replaceable`
// (what an earlier run of the same command wrote): replacing it must never delete a user's other files.
void RequireReplaceableOutputFolder(const std::string& folder, const std::vector<std::string>& replaceable);

}  // namespace colmapx
