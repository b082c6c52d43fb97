// rotation_prior_exporter / rotation_prior_importer: the rotation_priors table to and from the exchange
// formats of priors/prior_formats.h.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "base/database.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/view_graph.h"
#include "priors/prior_formats.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

void CheckDatabaseExists(const std::string& database_path) {
  if (!fs::is_regular_file(database_path)) throw std::runtime_error(database_path + ": database does not exist");
}

std::vector<NamedRotationPrior> ReadDatabasePriors(const colmap::Database& database) {
  std::vector<colmap::image_pair_t> pair_ids;
  std::vector<colmap::RotationPrior> priors;
  database.ReadAllRotationPriors(&pair_ids, &priors);
  std::vector<NamedRotationPrior> named;
  for (size_t k = 0; k < pair_ids.size(); ++k) {
    colmap::image_t id1, id2;
    colmap::Database::PairIdToImagePair(pair_ids[k], &id1, &id2);
    NamedRotationPrior prior;
    prior.image_name1 = database.ReadImage(id1).Name();
    prior.image_name2 = database.ReadImage(id2).Name();
    prior.cam2_from_cam1 = priors[k].qvec;
    prior.sigma_rad = IsotropicSigmaRad(priors[k]);
    prior.source = priors[k].source;
    prior.score = priors[k].score;
    named.push_back(prior);
  }
  return named;
}

}  // namespace

int RunRotationPriorExporter(int argc, char** argv) {
  std::string database_path, output_path, format = "glomap";
  double default_sigma_deg = 15.0;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("output_path", &output_path, "folder for the exported files");
  options.AddDefaultOption("format", &format, "glomap, 1dsfm, g2o or json");
  options.AddDefaultOption("default_sigma_deg", &default_sigma_deg, "for priors without sigma (g2o)");
  options.Parse(argc, argv);
  try {
    const PriorFormat prior_format = PriorFormatFromName(format);
    CheckDatabaseExists(database_path);
    if (fs::exists(output_path) && !fs::is_directory(output_path)) {
      throw std::runtime_error(output_path + ": exists and is not a folder");
    }
    const std::vector<NamedRotationPrior> priors = ReadDatabasePriors(colmap::Database(database_path));
    const PriorFiles files = WritePriorFiles(prior_format, priors, default_sigma_deg * M_PI / 180.0);
    fs::create_directories(output_path);
    for (const auto& [name, contents] : files) {
      WriteFileAtomically((fs::path(output_path) / name).string(), contents);
      std::cout << "Wrote " << (fs::path(output_path) / name).string() << std::endl;
    }
    std::cout << "Exported " << priors.size() << " rotation priors (" << format << ")" << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_prior_exporter: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

int RunRotationPriorImporter(int argc, char** argv) {
  std::string database_path, input_path, format = "glomap", source;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("input_path", &input_path, "folder with the files of one export");
  options.AddDefaultOption("format", &format, "glomap, 1dsfm, g2o or json");
  options.AddDefaultOption("source", &source, "source written for priors that name none");
  options.Parse(argc, argv);
  try {
    const PriorFormat prior_format = PriorFormatFromName(format);
    CheckDatabaseExists(database_path);
    const auto read_file = [&](const std::string& name) {
      const fs::path path = fs::path(input_path) / name;
      std::ifstream file(path);
      if (!file) throw std::runtime_error(path.string() + ": cannot read");
      std::ostringstream contents;
      contents << file.rdbuf();
      return contents.str();
    };
    const std::vector<NamedRotationPrior> priors = ReadPriorFiles(prior_format, read_file);

    colmap::Database database(database_path);
    // Resolve every name before writing anything.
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
      prior.source = priors[k].source.empty() ? (source.empty() ? "imported:" + format : source) : priors[k].source;
      database.WriteRotationPrior(ids[k].first, ids[k].second, prior);
    }
    std::cout << "Imported " << priors.size() << " rotation priors into " << database_path << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_prior_importer: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
