// A measured relative rotation between two images: an edge of the rotation graph.
#pragma once

#include <string>

#include <Eigen/Core>

#include "priors/connected_components.h"

namespace colmapx {

// Where an edge came from; averaging treats all alike, reports keep them apart.
enum class EdgeSource { kTwoViewGeometry, kModel, kRotationPrior };
const char* EdgeSourceName(EdgeSource source);

struct RelativeRotationEdge {
  ImageId image_id1 = 0;
  ImageId image_id2 = 0;
  // cam2_from_cam1 = R2 * R1^T (common/rotation_conventions.h).
  Eigen::Matrix3d cam2_from_cam1 = Eigen::Matrix3d::Identity();
  // Standard deviation of the rotation error, radians: the edge's weight is 1 / sigma^2.
  double sigma_rad = 0.0;
  int num_inliers = 0;  // feature matches behind the edge; 0 for priors
  EdgeSource source = EdgeSource::kTwoViewGeometry;
  bool from_network = false;  // a rotation prior the rotation network estimated
};

}  // namespace colmapx
