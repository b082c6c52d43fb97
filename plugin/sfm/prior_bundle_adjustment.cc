#include "plugin/sfm/prior_bundle_adjustment.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "common/atomic_file.h"
#include "common/defaults.h"
#include "common/units.h"
#include "controllers/bundle_adjustment.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/sparse_model_files.h"
#include "plugin/sfm/sparse_models.h"
#include "plugin/sfm/stored_rotation_priors.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

std::vector<colmap::RelativeRotationPrior> PriorsBetweenRegisteredImages(const std::string& database_path,
                                                                         const colmap::Reconstruction& model) {
  std::vector<colmap::RelativeRotationPrior> priors;
  for (const StoredRotationPrior& stored :
       ReadStoredRotationPriors(OpenDatabaseForReading(database_path), database_path)) {
    if (!model.IsImageRegistered(stored.image_id1) || !model.IsImageRegistered(stored.image_id2)) continue;
    colmap::RelativeRotationPrior prior;
    prior.image_id1 = stored.image_id1;
    prior.image_id2 = stored.image_id2;
    prior.qvec = stored.cam2_from_cam1;
    prior.sigma = std::isnan(stored.sigma_rad) ? DegToRad(kDefaultPriorSigmaDeg) : stored.sigma_rad;
    priors.push_back(prior);
  }
  return priors;
}

// The model's three files replace those in `folder`, each by a rename, after the adjustment succeeded: the
// folder's other files stay, and `folder` may be the input model (stock COLMAP's in-place idiom).
void WriteModelInto(const colmap::Reconstruction& model, const fs::path& folder) {
  const fs::path staging = TemporaryPathBeside((folder / "model").string());
  fs::remove_all(staging);
  fs::create_directories(staging);
  try {
    model.Write(staging.string());
    for (const char* name : {"cameras.bin", "images.bin", "points3D.bin"}) fs::rename(staging / name, folder / name);
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
  fs::remove_all(staging);
}

}  // namespace

size_t BundleAdjustWithDatabasePriors(const std::string& input_path, const std::string& output_path,
                                      const std::string& database_path, const colmap::OptionManager& options) {
  if (!options.bundle_adjustment->Check()) {
    throw std::invalid_argument("invalid BundleAdjustment.* option (see the message above)");
  }
  if (!fs::is_directory(input_path)) throw std::runtime_error(input_path + ": no such model folder");
  if (!fs::is_directory(output_path)) throw std::runtime_error(output_path + ": no such folder (create it first)");
  colmap::Reconstruction model;
  std::vector<colmap::RelativeRotationPrior> priors;
  if (database_path.empty()) {
    model = ReadSparseModel(input_path);
  } else {
    model = ReadModelOfDatabase(input_path, ReadDatabaseImageNames(database_path), database_path).reconstruction;
    priors = PriorsBetweenRegisteredImages(database_path, model);
  }
  if (model.NumRegImages() < 2)
    throw std::runtime_error(input_path + ": bundle adjustment needs two registered images");
  const size_t num_priors = priors.size();
  colmap::BundleAdjustmentController controller(options, &model);
  controller.SetRotationPriors(std::move(priors));
  controller.Start();
  controller.Wait();
  WriteModelInto(model, output_path);
  return num_priors;
}

}  // namespace colmapx
