// The one definition of a verified image pair, shared by the view graph, view_graph_analyzer and
// prior_pair_selector: what COLMAP's mapper links images with (its DatabaseCache with the default
// Mapper.ignore_watermarks 0) — a two-view geometry whose verification found a model (any configuration
// but UNDEFINED and DEGENERATE, WATERMARK and MULTIPLE included) with at least the mapper's minimum number of
// inlier matches. The view graph uses the verified pairs that also have a metric rotation.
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

bool IsVerifiedConfiguration(int config);
// A relative rotation with metric meaning: CALIBRATED, PLANAR, PANORAMIC or PLANAR_OR_PANORAMIC.
bool HasMetricRotation(int config);
bool IsVerifiedPair(const TwoViewPair& pair, int min_num_inliers);
// What COLMAP's verification says of a pair seen from one centre: PANORAMIC or PLANAR_OR_PANORAMIC.
bool IsPureRotationConfiguration(int config);

// Every row of the database's two_view_geometries (inlier count and configuration only, not the matches),
// read without modifying the database. Throws std::runtime_error naming the database.
std::vector<TwoViewPair> ReadTwoViewPairs(const std::string& database_path);

}  // namespace colmapx
