#include "plugin/sfm/sparse_models.h"

#include <algorithm>
#include <stdexcept>

#include "base/database.h"
#include "common/file_checks.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/sparse_model_files.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

bool IsModelFolder(const fs::path& path) {
  return fs::is_regular_file(path / "cameras.bin") || fs::is_regular_file(path / "cameras.txt");
}

}  // namespace

std::map<ImageId, std::string> ReadDatabaseImageNames(const std::string& database_path) {
  std::map<ImageId, std::string> names;
  for (const colmap::Image& image : OpenDatabaseForReading(database_path).ReadAllImages()) {
    names[image.ImageId()] = image.Name();
  }
  return names;
}

std::vector<fs::path> FindModelFolders(const fs::path& models_path) {
  if (!fs::is_directory(models_path)) {
    throw std::runtime_error(models_path.string() + ": not a folder of sparse models");
  }
  if (IsModelFolder(models_path)) return {models_path};
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(models_path)) {
    if (entry.is_directory() && IsModelFolder(entry.path())) folders.push_back(entry.path());
  }
  const auto numeric = [](const fs::path& p) {
    const std::string name = p.filename().string();
    return !name.empty() && std::all_of(name.begin(), name.end(), ::isdigit) ? std::stol(name) : -1L;
  };
  std::sort(folders.begin(), folders.end(), [&](const fs::path& a, const fs::path& b) {
    return numeric(a) != numeric(b) ? numeric(a) < numeric(b) : a < b;
  });
  return folders;
}

SparseModel ReadModelOfDatabase(const fs::path& folder, const std::map<ImageId, std::string>& database_image_names,
                                const std::string& database_path) {
  SparseModel model;
  model.path = folder.string();
  model.reconstruction = ReadSparseModel(folder);
  for (const colmap::image_t image_id : model.reconstruction.RegImageIds()) {
    const std::string& name = model.reconstruction.Image(image_id).Name();
    const auto it = database_image_names.find(image_id);
    if (it == database_image_names.end() || it->second != name) {
      throw std::runtime_error(folder.string() + ": image " + std::to_string(image_id) + " (" + name + ") is not in " +
                               database_path + " under that id; the model belongs to another database");
    }
    model.registered_image_ids.push_back(image_id);
  }
  if (model.registered_image_ids.empty()) {
    throw std::runtime_error(folder.string() + ": the model has no registered images");
  }
  std::sort(model.registered_image_ids.begin(), model.registered_image_ids.end());
  return model;
}

std::vector<SparseModel> ReadModelsOfDatabase(const std::string& models_path,
                                              const std::map<ImageId, std::string>& database_image_names,
                                              const std::string& database_path) {
  std::vector<SparseModel> models;
  if (models_path.empty()) return models;
  for (const fs::path& folder : FindModelFolders(models_path)) {
    models.push_back(ReadModelOfDatabase(folder, database_image_names, database_path));
  }
  return models;
}

}  // namespace colmapx
