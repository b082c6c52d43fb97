#include "plugin/sfm/verified_pairs.h"

#include <memory>
#include <stdexcept>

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
  const SqliteHandle database = OpenSqliteForReading(database_path);
  sqlite3* handle = database.get();
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(handle, "SELECT pair_id, rows, config FROM two_view_geometries;", -1, &statement, nullptr) !=
      SQLITE_OK) {
    throw std::runtime_error(database_path + ": no two_view_geometries table (" + sqlite3_errmsg(handle) + ")");
  }
  const std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> finalize(statement, sqlite3_finalize);
  std::vector<TwoViewPair> pairs;
  int status;
  while ((status = sqlite3_step(statement)) == SQLITE_ROW) {
    TwoViewPair pair;
    colmap::Database::PairIdToImagePair(static_cast<colmap::image_pair_t>(sqlite3_column_int64(statement, 0)),
                                        &pair.image_id1, &pair.image_id2);
    pair.num_inliers = sqlite3_column_int(statement, 1);
    pair.config = sqlite3_column_int(statement, 2);
    pairs.push_back(pair);
  }
  if (status != SQLITE_DONE) throw std::runtime_error(database_path + ": " + sqlite3_errmsg(handle));
  return pairs;
}

}  // namespace colmapx
