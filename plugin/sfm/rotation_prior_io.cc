#include "plugin/sfm/rotation_prior_io.h"

#include <filesystem>
#include <stdexcept>

#include "base/database.h"
#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/option_checks.h"
#include "common/text_file.h"
#include "common/units.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/stored_rotation_priors.h"
#include "priors/prior_formats.h"
#include "priors/prior_shards.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

std::vector<NamedRotationPrior> ReadDatabasePriors(const colmap::Database& database, const std::string& database_path) {
  std::vector<NamedRotationPrior> named;
  for (const StoredRotationPrior& stored : ReadStoredRotationPriors(database, database_path)) {
    NamedRotationPrior prior;
    prior.image_name1 = database.ReadImage(stored.image_id1).Name();
    prior.image_name2 = database.ReadImage(stored.image_id2).Name();
    prior.cam2_from_cam1 = stored.cam2_from_cam1;
    prior.sigma_rad = stored.sigma_rad;
    prior.source = stored.source;
    prior.score = stored.score;
    named.push_back(prior);
  }
  return named;
}

}  // namespace

void RotationPriorExportOptions::Check() const {
  PriorFormatFromName(format);
  CheckOptionPositive("default_sigma_deg", default_sigma_deg);
}

void RotationPriorImportOptions::Check() const { PriorFormatFromName(format); }

ExportedRotationPriors ExportRotationPriors(const std::string& database_path, const std::string& output_path,
                                            const RotationPriorExportOptions& options) {
  const PriorFormat format = PriorFormatFromName(options.format);
  RequireFolderOrAbsent(output_path);
  const std::vector<NamedRotationPrior> priors =
      ReadDatabasePriors(OpenDatabaseForReading(database_path), database_path);
  const PriorFiles files = WritePriorFiles(format, priors, DegToRad(options.default_sigma_deg));
  fs::create_directories(output_path);
  ExportedRotationPriors exported{priors.size(), {}};
  for (const auto& [name, contents] : files) {
    exported.files.push_back((fs::path(output_path) / name).string());
    WriteFileAtomically(exported.files.back(), contents);
  }
  return exported;
}

size_t ImportRotationPriors(const std::string& database_path, const std::string& input_path,
                            const RotationPriorImportOptions& options) {
  const PriorFormat format = PriorFormatFromName(options.format);
  RequireColmapDatabase(database_path);
  // Shard folders are json exports with their own description, whatever --format says.
  const std::vector<NamedRotationPrior> priors =
      HoldsPriorShards(input_path) ? ReadPriorShards(input_path) : ReadPriorFiles(format, [&](const std::string& name) {
        return ReadWholeFile((fs::path(input_path) / name).string());
      });
  colmap::Database database = OpenDatabaseForWriting(database_path);
  std::vector<std::pair<colmap::image_t, colmap::image_t>> ids;
  for (const NamedRotationPrior& prior : priors) {
    for (const std::string* name : {&prior.image_name1, &prior.image_name2}) {
      if (!database.ExistsImageWithName(*name)) {
        throw std::runtime_error(input_path + ": image " + *name + " is not in " + database_path);
      }
    }
    ids.emplace_back(database.ReadImageWithName(prior.image_name1).ImageId(),
                     database.ReadImageWithName(prior.image_name2).ImageId());
    if (ids.back().first == ids.back().second) {
      throw std::runtime_error(input_path + ": a prior joins " + prior.image_name1 + " to itself");
    }
  }
  colmap::DatabaseTransaction transaction(&database);
  for (size_t k = 0; k < priors.size(); ++k) {
    colmap::RotationPrior prior;
    prior.qvec = priors[k].cam2_from_cam1.normalized();
    prior.sigma = priors[k].sigma_rad;
    prior.score = priors[k].score;
    prior.source = !priors[k].source.empty() ? priors[k].source
                   : !options.source.empty() ? options.source
                                             : "imported:" + options.format;
    database.WriteRotationPrior(ids[k].first, ids[k].second, prior);
  }
  return priors.size();
}

}  // namespace colmapx
