// Checks of a user's paths made before any work starts, with one wording for each problem.
#pragma once

#include <string>

namespace colmapx {

// Throws std::runtime_error "PATH: no such database" unless `path` is a regular file: opening a missing
// database with SQLite would create an empty one.
void RequireExistingDatabase(const std::string& path);

}  // namespace colmapx
