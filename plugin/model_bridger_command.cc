#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <stdexcept>

#include "exe/sfm.h"
#include "optim/bundle_adjustment.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/model_bridging.h"
#include "priors/rotation_conventions.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

void PrintPlacements(const BridgingResult& result, std::ostream& out) {
  out << "Bridged model: " << result.reconstruction.NumRegImages() << " images\n";
  out << "  placement          | images | confidence |  scale | what\n";
  for (const BridgePlacement& placement : result.placements) {
    out << "  " << std::left << std::setw(18) << PlacementMethodName(placement.method) << std::right << " | "
        << std::setw(6) << placement.image_ids.size() << " | " << std::setw(10) << std::fixed << std::setprecision(2)
        << placement.confidence << " | " << std::setw(6) << std::setprecision(3) << placement.scale << " | "
        << placement.what;
    if (placement.bridge_edge >= 0) {
      const RelativeRotationEdge& edge = result.graph.edges[placement.bridge_edge];
      out << " (bridge " << result.graph.image_names.at(edge.image_id1) << " -- "
          << result.graph.image_names.at(edge.image_id2) << ", " << EdgeSourceName(edge.source) << ")";
    }
    out << "\n";
  }
  for (const std::string& what : result.unbridged) out << "  not bridged: " << what << "\n";
}

// Global bundle adjustment of the bridged model with the rotation priors that survived averaging: across
// a bridge the models share no points, and the priors are what holds the bridge's rotation.
void BundleAdjustWithPriors(const BridgingResult& result, const colmap::BundleAdjustmentOptions& options,
                            colmap::Reconstruction* reconstruction) {
  const std::vector<colmap::image_t>& ids = reconstruction->RegImageIds();
  colmap::BundleAdjustmentConfig config;
  for (const colmap::image_t id : ids) config.AddImage(id);
  config.SetConstantPose(ids[0]);
  config.SetConstantTvec(ids[1], {0});
  int num_priors = 0;
  for (size_t e = 0; e < result.graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = result.graph.edges[e];
    if (edge.source != EdgeSource::kRotationPrior || !result.rotations.edge_is_inlier[e]) continue;
    colmap::RelativeRotationPrior prior;
    prior.image_id1 = edge.image_id1;
    prior.image_id2 = edge.image_id2;
    prior.qvec = QuaternionFromRotationMatrix(edge.cam2_from_cam1);
    prior.sigma = edge.sigma_rad;
    config.AddRotationPrior(prior);
    ++num_priors;
  }
  std::cout << "Bundle adjustment with " << num_priors << " rotation priors" << std::endl;
  reconstruction->FilterObservationsWithNegativeDepth();
  colmap::BundleAdjuster adjuster(options, config);
  if (!adjuster.Solve(reconstruction)) throw std::runtime_error("bundle adjustment of the bridged model failed");
}

}  // namespace

int RunModelBridger(int argc, char** argv) {
  std::string database_path, image_path, input_path, output_path;
  ModelBridgingOptions bridging;
  double weak_match_max_error_deg = std::asin(bridging.weak_matches.baseline.max_epipolar_error_rad) * 180.0 / M_PI;
  colmap::OptionManager options;
  options.AddRequiredOption("database_path", &database_path);
  options.AddRequiredOption("image_path", &image_path);
  options.AddRequiredOption("input_path", &input_path, "folder of sparse models");
  options.AddRequiredOption("output_path", &output_path, "folder for the bridged model and bridges.json");
  options.AddDefaultOption("Bridging.use_pose_priors", &bridging.use_pose_priors);
  options.AddDefaultOption("Bridging.min_pose_priors_per_model", &bridging.min_pose_priors_per_model);
  options.AddDefaultOption("Bridging.use_weak_matches", &bridging.use_weak_matches,
                           "place models through raw matches with a placed image (direction + shared points)");
  options.AddDefaultOption("Bridging.min_weak_matches", &bridging.weak_matches.min_matches);
  options.AddDefaultOption("Bridging.weak_match_max_error_deg", &weak_match_max_error_deg,
                           "epipolar error of an inlier, degrees");
  options.AddDefaultOption("ViewGraph.min_num_inliers", &bridging.view_graph.min_num_inliers);
  options.AddDefaultOption("ViewGraph.default_prior_sigma_deg", &bridging.view_graph.default_prior_sigma_deg);
  options.AddDefaultOption("RotationAveraging.max_edge_error_deg", &bridging.rotation_averaging.max_edge_error_deg);
  bool bundle_adjust = true;
  options.AddDefaultOption("Bridging.bundle_adjust", &bundle_adjust, "prior-aware bundle adjustment at the end");
  options.AddMapperOptions();
  options.AddBundleAdjustmentOptions();
  options.Parse(argc, argv);
  bridging.weak_matches.baseline.max_epipolar_error_rad = std::sin(weak_match_max_error_deg * M_PI / 180.0);

  const fs::path staging = output_path + ".tmp";
  try {
    if (fs::exists(output_path) && !fs::is_directory(output_path)) {
      throw std::runtime_error(output_path + ": exists and is not a folder");
    }
    BridgingResult result = BridgeModels(database_path, input_path, bridging);
    if (result.reconstruction.NumRegImages() == 0) throw std::runtime_error(input_path + ": nothing to bridge");
    PrintPlacements(result, std::cout);

    fs::remove_all(staging);
    fs::create_directories(staging);
    if (result.all_co_located || result.reconstruction.NumRegImages() < 2) {
      result.reconstruction.Write(staging.string());  // no baseline: nothing to triangulate
    } else {
      if (colmap::RunPointTriangulatorImpl(result.reconstruction, database_path, image_path, staging.string(),
                                           *options.mapper, /*clear_points=*/false) != EXIT_SUCCESS) {
        throw std::runtime_error("triangulation of the bridged model failed");
      }
      if (bundle_adjust && result.reconstruction.NumPoints3D() > 0) {
        BundleAdjustWithPriors(result, *options.bundle_adjustment, &result.reconstruction);
        result.reconstruction.Write(staging.string());
      }
    }
    WriteFileAtomically((staging / "bridges.json").string(), BridgesToJson(result).dump(2) + "\n");
    fs::remove_all(output_path);
    fs::rename(staging, output_path);
    std::cout << "Bridged model and bridges.json: " << output_path << std::endl;
  } catch (const std::exception& error) {
    fs::remove_all(staging);
    std::cerr << "ERROR: model_bridger: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
