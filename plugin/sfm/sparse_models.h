// Reading the sparse models that `mapper` wrote for a database, checked against that database.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "base/reconstruction.h"
#include "priors/connected_components.h"

namespace colmapx {

struct SparseModel {
  std::string path;
  colmap::Reconstruction reconstruction;
  std::vector<ImageId> registered_image_ids;  // sorted
};

// The names of a database's images by id. Throws std::runtime_error when the database does not exist
// (opening it would create an empty one).
std::map<ImageId, std::string> ReadDatabaseImageNames(const std::string& database_path);

// The model folders under `models_path` in mapper's numeric order (0, 1, ..., 10), or `models_path`
// itself when it holds a model. Throws std::runtime_error when it is not a folder.
std::vector<std::filesystem::path> FindModelFolders(const std::filesystem::path& models_path);

// Throws std::runtime_error when an image of the model is not the database's image of that id and name,
// or when the model has no registered image.
SparseModel ReadModelOfDatabase(const std::filesystem::path& folder,
                                const std::map<ImageId, std::string>& database_image_names,
                                const std::string& database_path);

// Every model under `models_path` (none when it is empty).
std::vector<SparseModel> ReadModelsOfDatabase(const std::string& models_path,
                                              const std::map<ImageId, std::string>& database_image_names,
                                              const std::string& database_path);

}  // namespace colmapx
