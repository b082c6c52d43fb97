// The rotation_priors table of a COLMAP database, read and checked once for every part that uses it (the view
// graph of the averager and the bridging, bundle adjustment, the exporter).
#pragma once

#include <string>
#include <vector>

#include "base/database.h"
#include "common/image_id.h"
#include "common/rotation_conventions.h"

namespace colmapx {

struct StoredRotationPrior {
  ImageId image_id1 = 0;
  ImageId image_id2 = 0;
  QuaternionWxyz cam2_from_cam1 = QuaternionWxyz(1, 0, 0, 0);  // unit
  double sigma_rad = 0.0;                                      // > 0, or NaN when stored without sigma and covariance
  std::string source;
  double score = 0.0;  // NaN when unknown
};

// A stored prior's isotropic sigma in radians: its sigma, else sqrt(trace / 3) of its covariance, else NaN.
double IsotropicSigmaRad(const colmap::RotationPrior& prior);

// Every prior of the database in pair order, each valid by priors/prior_validation.h. Throws
// std::runtime_error naming the database and the pair: an image that is not in the database, a rotation or
// sigma that is not valid.
std::vector<StoredRotationPrior> ReadStoredRotationPriors(const colmap::Database& database,
                                                          const std::string& database_path);

}  // namespace colmapx
