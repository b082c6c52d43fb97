#include "plugin/sfm/bridged_model_refinement.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <unordered_map>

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

// The pairs of the network priors left out because no matching has checked the overlap they claim, one
// "name1 name2" line each: a match list for COLMAP's matches_importer (--match_type pairs).
std::string UncheckedPriorPairs(const ViewGraph& graph) {
  std::string pairs;
  for (const ContradictedPrior& prior : graph.contradicted_priors) {
    if (prior.matching_tried) continue;
    pairs += graph.image_names.at(prior.image_id1) + " " + graph.image_names.at(prior.image_id2) + "\n";
  }
  return pairs;
}

// The index of the placement of every image placed as part of a sparse model.
std::unordered_map<ImageId, size_t> ModelPlacementOfImage(const BridgingResult& result) {
  std::unordered_map<ImageId, size_t> placement_of;
  for (size_t p = 0; p < result.placements.size(); ++p) {
    const BridgePlacement& placement = result.placements[p];
    const auto& models = result.graph.model_paths;
    if (std::find(models.begin(), models.end(), placement.subject) == models.end()) continue;
    for (const ImageId id : placement.image_ids) placement_of.emplace(id, p);
  }
  return placement_of;
}

// A group of images linked by points that is one placed model and nothing else is that model as the mapper
// adjusted it, moved rigidly (the triangulator has already adjusted any point it added): adjusting it again
// moves its cost by millionths of a pixel (1,000 images in 5 such groups: 0.342849 -> 0.342831 px, 6 s), and
// its rotation against the other groups, which share no point with it, only as the rotation averaging already
// set it from the same priors. The groups bridging made are adjusted: images of two or more placements that
// now share points, and images placed on their own.
bool BridgingJoined(const std::vector<ImageId>& group, const std::unordered_map<ImageId, size_t>& model_placement_of) {
  const auto first = model_placement_of.find(group.front());
  if (first == model_placement_of.end()) return true;
  return std::any_of(group.begin(), group.end(), [&](ImageId id) {
    const auto placement = model_placement_of.find(id);
    return placement == model_placement_of.end() || placement->second != first->second;
  });
}

// False when no group needed it (the reconstruction is then unchanged).
bool BundleAdjustWithPriors(const BridgingResult& result, const colmap::BundleAdjustmentOptions& options,
                            colmap::Reconstruction* reconstruction) {
  const std::unordered_map<ImageId, size_t> model_placement_of = ModelPlacementOfImage(result);
  std::vector<std::vector<ImageId>> adjusted;
  size_t num_kept = 0;
  for (std::vector<ImageId>& group : ImagesLinkedByPoints(*reconstruction)) {
    if (BridgingJoined(group, model_placement_of)) {
      adjusted.push_back(std::move(group));
    } else {
      ++num_kept;
    }
  }
  std::cout << "Bundle adjustment: " << adjusted.size() << " groups of images that bridging joined by points; "
            << num_kept << " placed models kept as the mapper adjusted them (they share no point with the rest)"
            << std::endl;
  if (adjusted.empty()) return false;
  std::unordered_map<ImageId, size_t> group_of;
  for (size_t g = 0; g < adjusted.size(); ++g) {
    for (const ImageId id : adjusted[g]) group_of.emplace(id, g);
  }
  colmap::BundleAdjustmentConfig config;
  for (const std::vector<ImageId>& group : adjusted) {
    for (const ImageId id : group) config.AddImage(id);
  }
  std::vector<bool> rotated_by_priors(adjusted.size(), false);
  int num_priors = 0;
  for (size_t e = 0; e < result.graph.edges.size(); ++e) {
    const RelativeRotationEdge& edge = result.graph.edges[e];
    if (edge.source != EdgeSource::kRotationPrior || !result.rotations.edge_is_inlier[e] ||
        result.bridges.edge_rejected[e] || !group_of.count(edge.image_id1) || !group_of.count(edge.image_id2)) {
      continue;
    }
    colmap::RelativeRotationPrior prior;
    prior.image_id1 = edge.image_id1;
    prior.image_id2 = edge.image_id2;
    prior.qvec = QuaternionFromRotationMatrix(edge.cam2_from_cam1);
    prior.sigma = edge.sigma_rad;
    config.AddRotationPrior(prior);
    ++num_priors;
    const size_t group1 = group_of.at(edge.image_id1), group2 = group_of.at(edge.image_id2);
    if (group1 != group2) rotated_by_priors[std::max(group1, group2)] = true;
  }
  // COLMAP's gauge (the first image's pose, one coordinate of the second's position) for the first group;
  // the others share no point with it: each has its own position and scale fixed the same way, and its
  // rotation left to the priors that reach another group (fixed too where none does).
  for (size_t g = 0; g < adjusted.size(); ++g) {
    const std::vector<ImageId>& group = adjusted[g];
    if (g == 0 || !rotated_by_priors[g]) {
      config.SetConstantPose(group[0]);
    } else {
      config.SetConstantTvec(group[0], {0, 1, 2});
    }
    if (group.size() > 1) config.SetConstantTvec(group[1], {0});
  }
  std::cout << "Bundle adjustment with " << num_priors << " rotation priors" << std::endl;
  reconstruction->FilterObservationsWithNegativeDepth();
  colmap::BundleAdjuster adjuster(options, config);
  if (!adjuster.Solve(reconstruction)) throw std::runtime_error("bundle adjustment of the bridged model failed");
  return true;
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
  if (options.bundle_adjust && result->reconstruction.NumPoints3D() > 0 &&
      BundleAdjustWithPriors(*result, bundle_adjustment_options, &result->reconstruction)) {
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
                                               "points3D.txt", "bridges.json", "bridge_candidates.png",
                                               kPairsToMatchFile});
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
    const std::string pairs_to_match = UncheckedPriorPairs(result.graph);
    if (!pairs_to_match.empty()) WriteFileAtomically((fs::path(staging) / kPairsToMatchFile).string(), pairs_to_match);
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
