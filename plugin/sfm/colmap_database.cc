#include "plugin/sfm/colmap_database.h"

#include <stdexcept>

#include "common/file_checks.h"

namespace colmapx {
namespace {

constexpr const char* kColmapTables[] = {"cameras",     "images",  "keypoints",
                                         "descriptors", "matches", "two_view_geometries"};

// The first column of the first row of `sql`, or -1 without a row; throws with SQLite's message.
long long QueryInteger(sqlite3* handle, const std::string& path, const std::string& sql) {
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(handle, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(handle);
    sqlite3_finalize(statement);
    throw std::runtime_error(path + ": not an SQLite database (" + message + ")");
  }
  const int status = sqlite3_step(statement);
  const long long value = status == SQLITE_ROW ? sqlite3_column_int64(statement, 0) : -1;
  const std::string message = sqlite3_errmsg(handle);
  sqlite3_finalize(statement);
  if (status != SQLITE_ROW && status != SQLITE_DONE) throw std::runtime_error(path + ": " + message);
  return value;
}

bool HasTable(sqlite3* handle, const std::string& path, const std::string& table) {
  return QueryInteger(handle, path, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='" + table + "';") >
         0;
}

}  // namespace

SqliteHandle OpenSqliteForReading(const std::string& path) {
  RequireExistingDatabase(path);
  sqlite3* raw = nullptr;
  // Read-write without SQLITE_OPEN_CREATE, then query_only: see colmap_patches/0004.
  const int status = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
  SqliteHandle handle(raw, sqlite3_close);
  if (status != SQLITE_OK) {
    throw std::runtime_error(path + ": cannot open (" + (raw ? sqlite3_errmsg(raw) : "out of memory") + ")");
  }
  sqlite3_exec(raw, "PRAGMA query_only=ON;", nullptr, nullptr, nullptr);
  return handle;
}

void ForEachRow(const std::string& path, const std::string& table, const std::string& sql,
                const std::function<void(sqlite3_stmt*)>& row) {
  const SqliteHandle database = OpenSqliteForReading(path);
  sqlite3* handle = database.get();
  sqlite3_stmt* statement = nullptr;
  if (sqlite3_prepare_v2(handle, sql.c_str(), -1, &statement, nullptr) != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(handle);
    sqlite3_finalize(statement);
    throw std::runtime_error(path + ": no " + table + " table (" + message + ")");
  }
  const std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)> finalize(statement, sqlite3_finalize);
  int status;
  while ((status = sqlite3_step(statement)) == SQLITE_ROW) row(statement);
  if (status != SQLITE_DONE) throw std::runtime_error(path + ": " + sqlite3_errmsg(handle));
}

void RequireColmapDatabase(const std::string& path) {
  const SqliteHandle handle = OpenSqliteForReading(path);
  QueryInteger(handle.get(), path, "SELECT count(*) FROM sqlite_master;");
  for (const char* table : kColmapTables) {
    if (!HasTable(handle.get(), path, table)) {
      throw std::runtime_error(path + ": not a COLMAP database (it has no table `" + table + "`)");
    }
  }
  if (!HasTable(handle.get(), path, "rotation_priors")) return;
  // COLMAP keys a pair by pair_id = kMaxNumImages * smaller id + larger id (base/database.cc).
  const long long mismatched =
      QueryInteger(handle.get(), path,
                   "SELECT pair_id FROM rotation_priors WHERE image_id1 >= image_id2 OR pair_id != " +
                       std::to_string(colmap::Database::kMaxNumImages) + " * image_id1 + image_id2 LIMIT 1;");
  if (mismatched >= 0) {
    throw std::runtime_error(path + ": rotation_priors row with pair_id " + std::to_string(mismatched) +
                             " disagrees with its image_id1 and image_id2");
  }
  const long long bad_covariance = QueryInteger(
      handle.get(), path,
      "SELECT pair_id FROM rotation_priors WHERE covariance IS NOT NULL AND length(covariance) != 72 LIMIT 1;");
  if (bad_covariance >= 0) {
    throw std::runtime_error(path + ": rotation_priors row with pair_id " + std::to_string(bad_covariance) +
                             " has a covariance that is not 9 float64 values");
  }
}

colmap::Database OpenDatabaseForReading(const std::string& path) {
  RequireColmapDatabase(path);
  return colmap::Database(path, colmap::Database::ReadOnly{});
}

colmap::Database OpenDatabaseForWriting(const std::string& path) {
  RequireColmapDatabase(path);
  return colmap::Database(path);
}

}  // namespace colmapx
