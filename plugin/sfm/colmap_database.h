// Opening a user's COLMAP database: checked first (exists, is SQLite, has COLMAP's tables, rotation prior rows
// that COLMAP can read), then read-only for every command that only reads it.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include <sqlite3.h>

#include "base/database.h"

namespace colmapx {

// Throws std::runtime_error naming the file and the problem: missing, not an SQLite database, not a COLMAP
// database (a table of COLMAP's is missing), or a rotation_priors row whose pair_id disagrees with its image
// ids or whose covariance is not 9 values. Changes nothing in the file.
void RequireColmapDatabase(const std::string& path);

// The checked database, opened read-only (colmap_patches/0004): nothing is created or changed in it.
colmap::Database OpenDatabaseForReading(const std::string& path);
// The checked database, opened for writing (a rotation_priors table it lacks is created).
colmap::Database OpenDatabaseForWriting(const std::string& path);

using SqliteHandle = std::unique_ptr<sqlite3, int (*)(sqlite3*)>;
// A plain SQLite connection that cannot write (query_only), for reading columns COLMAP's API does not expose.
// Throws std::runtime_error when the file is missing or not an SQLite database.
SqliteHandle OpenSqliteForReading(const std::string& path);

// Calls `row` for every result row of `sql`, a query of `table` on a connection that cannot write. Throws
// std::runtime_error naming the database: "no TABLE table (...)" when the query cannot be prepared, SQLite's
// message when a step fails.
void ForEachRow(const std::string& path, const std::string& table, const std::string& sql,
                const std::function<void(sqlite3_stmt*)>& row);

}  // namespace colmapx
