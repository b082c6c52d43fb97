#include "plugin/sfm/bridged_model_refinement.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/rotation_conventions.h"
#include "exe/sfm.h"
#include "plugin/sfm/bridge_candidate_drawing.h"
#include "priors/connected_components.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

// The registered images in groups that share 3-D points, the group of the first image first.
std::vector<std::vector<ImageId>> ImagesLinkedByPoints(const colmap::Reconstruction& reconstruction) {
  std::vector<std::pair<ImageId, ImageId>> links;
  for (const auto& [id, point] : reconstruction.Points3D()) {
    const auto& track = point.Track().Elements();
    for (size_t k = 1; k < track.size(); ++k) links.emplace_back(track[0].image_id, track[k].image_id);
  }
  const std::vector<ImageId>& ids = reconstruction.RegImageIds();
  ConnectedComponents linked = FindConnectedComponents(ids, links);
  std::vector<ImageId>& first = linked.components[linked.component_of.at(ids[0])];
  const auto gauge_image = std::find(first.begin(), first.end(), ids[0]);
  std::rotate(first.begin(), gauge_image, gauge_image + 1);  // the first image first, as COLMAP's gauge
  std::swap(linked.components.front(), first);
  return linked.components;
}

// COLMAP's gauge (the first image's pose, one coordinate of the second's position) fixes the part that
// shares points with the first image. A part bridged by rotation alone shares none: its position and scale
// would be free, and the solver would wander along them for dozens of iterations. Each such part gets its
// own position and scale fixed the same way, its rotation left to the priors.
void FixGauge(const colmap::Reconstruction& reconstruction, colmap::BundleAdjustmentConfig* config) {
  const std::vector<std::vector<ImageId>> parts = ImagesLinkedByPoints(reconstruction);
  for (size_t p = 0; p < parts.size(); ++p) {
    const std::vector<ImageId>& part = parts[p];
    if (p == 0) {
      config->SetConstantPose(part[0]);
    } else {
      config->SetConstantTvec(part[0], {0, 1, 2});
    }
    if (part.size() > 1) config->SetConstantTvec(part[1], {0});
  }
}

void BundleAdjustWithPriors(const BridgingResult& result, const colmap::BundleAdjustmentOptions& options,
                            colmap::Reconstruction* reconstruction) {
  const std::vector<colmap::image_t>& ids = reconstruction->RegImageIds();
  colmap::BundleAdjustmentConfig config;
  for (const colmap::image_t id : ids) config.AddImage(id);
  FixGauge(*reconstruction, &config);
  int num_priors = 0;
  for (size_t e = 0; e < result.graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = result.graph.edges[e];
    if (edge.source != EdgeSource::kRotationPrior || !result.rotations.edge_is_inlier[e] ||
        result.bridges.edge_rejected[e] || !reconstruction->ExistsImage(edge.image_id1) ||
        !reconstruction->ExistsImage(edge.image_id2)) {
      continue;
    }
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

// Triangulation and bundle adjustment of the bridged cameras, written into `folder`.
void TriangulateAndAdjust(const std::string& database_path, const std::string& image_path, const std::string& folder,
                          const ModelBridgingOptions& options, const colmap::IncrementalMapperOptions& mapper_options,
                          const colmap::BundleAdjustmentOptions& bundle_adjustment_options, BridgingResult* result) {
  // Nothing bridged: the reference model as the mapper left it. No baseline: nothing to triangulate.
  if (result->reference_only || result->all_co_located || result->reconstruction.NumRegImages() < 2) {
    result->reconstruction.Write(folder);
    return;
  }
  if (colmap::RunPointTriangulatorImpl(result->reconstruction, database_path, image_path, folder, mapper_options,
                                       /*clear_points=*/false) != EXIT_SUCCESS) {
    throw std::runtime_error("triangulation of the bridged model failed");
  }
  if (options.bundle_adjust && result->reconstruction.NumPoints3D() > 0) {
    BundleAdjustWithPriors(*result, bundle_adjustment_options, &result->reconstruction);
    result->reconstruction.Write(folder);
  }
}

}  // namespace

BridgingResult BridgeModelsIntoFolder(const std::string& database_path, const std::string& image_path,
                                      const std::string& models_path, const std::string& output_path,
                                      const ModelBridgingOptions& options,
                                      const colmap::IncrementalMapperOptions& mapper_options,
                                      const colmap::BundleAdjustmentOptions& bundle_adjustment_options) {
  if (!fs::is_directory(image_path)) throw std::runtime_error(image_path + ": no such image folder");
  RequireOutputApartFromInputs(output_path, {database_path, image_path, models_path});
  RequireOutputOutside(output_path, models_path);
  RequireReplaceableOutputFolder(output_path, {"cameras.bin", "images.bin", "points3D.bin", "cameras.txt", "images.txt",
                                               "points3D.txt", "bridges.json", "bridge_candidates.png"});
  BridgingResult result = BridgeModels(database_path, models_path, image_path, options);
  if (result.reconstruction.NumRegImages() == 0) throw std::runtime_error(models_path + ": nothing to bridge");
  PrintPlacements(result, std::cout);
  RemoveTemporariesOfEndedProcesses(output_path);
  const std::string staging = TemporaryPathBeside(output_path);
  fs::remove_all(staging);
  try {
    fs::create_directories(staging);
    TriangulateAndAdjust(database_path, image_path, staging, options, mapper_options, bundle_adjustment_options,
                         &result);
    WriteFileAtomically((fs::path(staging) / "bridges.json").string(), BridgesToJson(result).dump(2) + "\n");
    if (HasBridgeCandidates(result.bridges)) {
      cv::imwrite((fs::path(staging) / "bridge_candidates.png").string(), DrawBridgeCandidates(result.bridges));
    }
    fs::remove_all(output_path);
    fs::rename(staging, output_path);
  } catch (...) {
    fs::remove_all(staging);
    throw;
  }
  return result;
}

}  // namespace colmapx
