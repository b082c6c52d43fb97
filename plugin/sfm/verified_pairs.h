// The one definition of a verified image pair, shared by the view graph, view_graph_analyzer and
// prior_pair_selector: a two-view geometry that COLMAP's verification found geometrically consistent
// (CALIBRATED, UNCALIBRATED, PLANAR, PANORAMIC or PLANAR_OR_PANORAMIC — not DEGENERATE, WATERMARK or
// MULTIPLE) with at least the mapper's minimum number of inlier matches.
#pragma once

#include <string>
#include <vector>

#include "priors/connected_components.h"

namespace colmapx {

struct TwoViewPair {
  ImageId image_id1 = 0, image_id2 = 0;  // image_id1 < image_id2
  int num_inliers = 0;
  int config = 0;  // COLMAP's TwoViewGeometry::ConfigurationType
};

bool IsGeometricConfiguration(int config);
// A relative rotation with metric meaning: every geometric configuration but UNCALIBRATED.
bool HasMetricRotation(int config);
bool IsVerifiedPair(const TwoViewPair& pair, int min_num_inliers);

// Every row of the database's two_view_geometries (inlier count and configuration only, not the matches),
// read without modifying the database. Throws std::runtime_error naming the database.
std::vector<TwoViewPair> ReadTwoViewPairs(const std::string& database_path);

}  // namespace colmapx
