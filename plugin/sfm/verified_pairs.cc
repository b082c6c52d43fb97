#include "plugin/sfm/verified_pairs.h"

#include <sqlite3.h>

#include "base/database.h"
#include "plugin/sfm/colmap_database.h"

namespace colmapx {

bool IsVerifiedConfiguration(int config) {
  return config != colmap::TwoViewGeometry::UNDEFINED && config != colmap::TwoViewGeometry::DEGENERATE;
}

bool HasMetricRotation(int config) {
  using Geometry = colmap::TwoViewGeometry;
  return config == Geometry::CALIBRATED || config == Geometry::PLANAR || config == Geometry::PANORAMIC ||
         config == Geometry::PLANAR_OR_PANORAMIC;
}

bool IsVerifiedPair(const TwoViewPair& pair, int min_num_inliers) {
  return IsVerifiedConfiguration(pair.config) && pair.num_inliers >= min_num_inliers;
}

bool IsPureRotationConfiguration(int config) {
  return config == colmap::TwoViewGeometry::PANORAMIC || config == colmap::TwoViewGeometry::PLANAR_OR_PANORAMIC;
}

std::vector<TwoViewPair> ReadTwoViewPairs(const std::string& database_path) {
  std::vector<TwoViewPair> pairs;
  ForEachRow(database_path, "two_view_geometries", "SELECT pair_id, rows, config FROM two_view_geometries;",
             [&](sqlite3_stmt* row) {
               TwoViewPair pair;
               colmap::Database::PairIdToImagePair(static_cast<colmap::image_pair_t>(sqlite3_column_int64(row, 0)),
                                                   &pair.image_id1, &pair.image_id2);
               pair.num_inliers = sqlite3_column_int(row, 1);
               pair.config = sqlite3_column_int(row, 2);
               pairs.push_back(pair);
             });
  return pairs;
}

}  // namespace colmapx
