// rotation_prior_estimator: runs the rotation network on image pairs of a COLMAP database (a pair list of
// prior_pair_selector, or its selection computed here from the sparse models) and writes every estimate to
// the rotation_priors table in one transaction, with the weights' id as source. Each image is embedded once.
// Re-running with the same weights replaces the same rows with the same values (idempotent).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include "base/database.h"
#include "model/image_io.h"
#include "model/network_input.h"
#include "model/rotation_estimator.h"
#include "plugin/commands.h"
#include "plugin/default_weights.h"
#include "plugin/prior_pair_selection.h"
#include "plugin/sparse_models.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

std::vector<std::pair<std::string, std::string>> ReadPairList(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot read the pair list");
  std::vector<std::pair<std::string, std::string>> pairs;
  std::string line;
  for (int number = 1; std::getline(stream, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name1, name2;
    if (!(fields >> name1 >> name2)) throw std::runtime_error(path + ":" + std::to_string(number) + ": expected NAME1 NAME2");
    pairs.emplace_back(name1, name2);
  }
  return pairs;
}

}  // namespace

int RunRotationPriorEstimator(int argc, char** argv) {
  std::string database_path, image_path, pairs_path, input_path, weights;
  int num_threads = 2, batch_size = 32;
  double fov_deg = 90.0;
  PriorPairSelectionOptions selection;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("image_path", &image_path);
  options.AddDefaultOption("pairs_path", &pairs_path, "NAME1 NAME2 per line; default: select pairs from the models");
  options.AddDefaultOption("input_path", &input_path, "sparse models, for the pair selection");
  options.AddDefaultOption("weights", &weights, "default: the shipped weights");
  options.AddDefaultOption("fov_deg", &fov_deg, "the network's field of view");
  options.AddDefaultOption("batch_size", &batch_size);
  options.AddDefaultOption("num_threads", &num_threads);
  AddPriorPairSelectionOptions(&options, &selection);
  options.Parse(argc, argv);
  try {
    torch::set_num_threads(num_threads);
    if (!fs::is_regular_file(database_path)) throw std::runtime_error(database_path + ": no such database");
    std::vector<std::pair<std::string, std::string>> named_pairs;
    {
      colmap::Database database(database_path);
      if (!pairs_path.empty()) {
        named_pairs = ReadPairList(pairs_path);
      } else {
        const std::vector<SparseModel> models =
            ReadModelsOfDatabase(input_path, ReadDatabaseImageNames(database_path), database_path);
        for (const PriorPairCandidate& c : SelectPriorPairs(database_path, models, selection)) {
          named_pairs.emplace_back(database.ReadImage(c.image_id1).Name(), database.ReadImage(c.image_id2).Name());
        }
      }
    }
    if (named_pairs.empty()) {
      std::cout << "No pairs need a rotation prior; the database is unchanged." << std::endl;
      return EXIT_SUCCESS;
    }
    RotationEstimator estimator(ResolveWeightsPath(weights));
    colmap::Database database(database_path);
    std::vector<std::pair<colmap::image_t, colmap::image_t>> ids;
    // Validate and embed everything before the database is touched.
    for (const auto& [name1, name2] : named_pairs) {
      for (const std::string& name : {name1, name2}) {
        if (!database.ExistsImageWithName(name)) {
          throw std::runtime_error((pairs_path.empty() ? database_path : pairs_path) + ": image " + name +
                                   " is not in " + database_path);
        }
        if (estimator.HasImage(name)) continue;
        const colmap::Image image = database.ReadImageWithName(name);
        const colmap::Camera camera = database.ReadCamera(image.CameraId());
        const cv::Mat pixels = ReadColorImage((fs::path(image_path) / name).string());
        estimator.AddImage(name, NetworkCropOfImage(pixels, estimator.image_size(), fov_deg,
                                                    camera.MeanFocalLength() * pixels.cols / camera.Width()));
      }
      ids.emplace_back(database.ReadImageWithName(name1).ImageId(), database.ReadImageWithName(name2).ImageId());
      if (ids.back().first == ids.back().second) throw std::runtime_error("a pair joins " + name1 + " to itself");
    }
    std::cout << "Embedded " << estimator.num_embeddings_computed() << " images for " << named_pairs.size()
              << " pairs" << std::endl;
    const std::vector<RotationEstimate> estimates = estimator.EstimatePairs(named_pairs, batch_size);
    {
      colmap::DatabaseTransaction transaction(&database);
      for (size_t k = 0; k < estimates.size(); ++k) {
        colmap::RotationPrior prior;
        prior.qvec = estimates[k].cam2_from_cam1;
        prior.sigma = estimates[k].sigma_deg * M_PI / 180.0;
        prior.score = estimates[k].swap_disagreement_deg;
        prior.source = "rotation_network:" + estimator.weights_id();
        database.WriteRotationPrior(ids[k].first, ids[k].second, prior);
      }
    }
    std::cout << "Wrote " << estimates.size() << " rotation priors (source rotation_network:" << estimator.weights_id()
              << ") into " << database_path << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_prior_estimator: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
