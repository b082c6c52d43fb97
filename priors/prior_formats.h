// Rotation priors in the exchange formats of external rotation averaging and bundle adjustment tools.
// Every format stores what the rotation_priors table stores: cam2_from_cam1 of an image pair, its sigma
// and its source, converted to the format's own convention:
//   glomap  relative_poses.txt  "NAME1 NAME2 QW QX QY QZ TX TY TZ SIGMA_DEG SOURCE"; GLOMAP's / COLMAP 4's
//           relative-pose text (x2 = R x1 + t) plus two columns that GLOMAP ignores; t = 0 (rotation only).
//   1dsfm   EGs.txt "I J R_ij(9, row-major) t_ij(3)" + list.txt (image names, line index = I): Bundler camera
//           axes (y up, z backwards), R_ij = R_i R_j^T = D R^T D with D = diag(1, -1, -1); t = 0.
//   g2o     priors.g2o: VERTEX_SE3:QUAT per image (identity placeholders, world_from_body) and
//           "EDGE_SE3:QUAT I J tx ty tz qx qy qz qw INFO(21)", the measurement T_I^-1 T_J (= cam1_from_cam2)
//           with information diag(eps, eps, eps, 4/sigma^2 x3): g2o's error uses vec(q) ~ theta / 2.
//           names.txt maps vertex ids (line index) to image names.
//   json    rotation_priors.json: {"convention": ..., "priors": [{"image1", "image2", "qvec" (w, x, y, z),
//           "sigma_deg", "source", "score"}]}.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace colmapx {

struct NamedRotationPrior {
  std::string image_name1;
  std::string image_name2;
  Eigen::Vector4d cam2_from_cam1 = Eigen::Vector4d(1, 0, 0, 0);  // Hamilton w, x, y, z
  double sigma_rad = std::numeric_limits<double>::quiet_NaN();   // NaN when unknown
  std::string source;
  double score = 0.0;  // NaN when unknown
};

enum class PriorFormat { kGlomap, kOneDsfm, kG2o, kJson };

// "glomap", "1dsfm", "g2o" or "json"; throws std::invalid_argument otherwise.
PriorFormat PriorFormatFromName(const std::string& name);

// The files of one export: file name -> contents.
using PriorFiles = std::map<std::string, std::string>;

// Throws std::invalid_argument for a name with whitespace (no format can hold it) or a prior that is not
// valid (prior_validation.h). A sigma a format needs but that is absent becomes `default_sigma_rad` (g2o).
PriorFiles WritePriorFiles(PriorFormat format, const std::vector<NamedRotationPrior>& priors, double default_sigma_rad);

// Reads what WritePriorFiles wrote (and files of the same format from other tools). `read_file` returns a
// file's contents by name and throws std::runtime_error naming the path when it is missing. Throws
// std::runtime_error naming the file and line for malformed input or an invalid prior (prior_validation.h:
// quaternions are returned normalised), and naming the pair when a pair has two priors.
std::vector<NamedRotationPrior> ReadPriorFiles(PriorFormat format,
                                               const std::function<std::string(const std::string&)>& read_file);

}  // namespace colmapx
