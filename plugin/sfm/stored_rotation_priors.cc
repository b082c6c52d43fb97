#include "plugin/sfm/stored_rotation_priors.h"

#include <cmath>
#include <stdexcept>

#include "priors/prior_validation.h"

namespace colmapx {

double IsotropicSigmaRad(const colmap::RotationPrior& prior) {
  if (!std::isnan(prior.sigma) || !prior.HasCovariance()) return prior.sigma;
  return std::sqrt(prior.covariance.trace() / 3.0);
}

std::vector<StoredRotationPrior> ReadStoredRotationPriors(const colmap::Database& database,
                                                          const std::string& database_path) {
  std::vector<colmap::image_pair_t> pair_ids;
  std::vector<colmap::RotationPrior> priors;
  database.ReadAllRotationPriors(&pair_ids, &priors);
  std::vector<StoredRotationPrior> stored;
  stored.reserve(priors.size());
  for (size_t k = 0; k < pair_ids.size(); ++k) {
    StoredRotationPrior prior;
    colmap::Database::PairIdToImagePair(pair_ids[k], &prior.image_id1, &prior.image_id2);
    const std::string where = database_path + ": rotation prior of images " + std::to_string(prior.image_id1) +
                              " and " + std::to_string(prior.image_id2);
    if (!database.ExistsImage(prior.image_id1) || !database.ExistsImage(prior.image_id2)) {
      throw std::runtime_error(where + " names an image that is not in the database");
    }
    try {
      prior.cam2_from_cam1 = ValidPriorQuaternion(priors[k].qvec);
      prior.sigma_rad = ValidPriorSigmaRad(IsotropicSigmaRad(priors[k]));
    } catch (const std::invalid_argument& error) {
      throw std::runtime_error(where + " is not valid: " + error.what());
    }
    prior.source = priors[k].source;
    prior.score = priors[k].score;
    stored.push_back(prior);
  }
  return stored;
}

}  // namespace colmapx
