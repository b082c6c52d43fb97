#include "plugin/sfm/model_bridging.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "base/database.h"
#include "common/defaults.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "feature/utils.h"
#include "plugin/sfm/bridge_placement_strategies.h"
#include "plugin/sfm/colmap_database.h"
#include "plugin/sfm/verified_pairs.h"

namespace colmapx {
namespace {

void ListUnbridged(const BridgePlacementState& state, BridgingResult* result) {
  for (const SparseModel& model : state.models()) {
    if (!state.IsPlaced(model)) result->unbridged.push_back(model.path);
  }
  for (const auto& [id, name] : result->graph.image_names) {
    bool in_model = false;
    for (const SparseModel& model : state.models()) {
      in_model |= std::binary_search(model.registered_image_ids.begin(), model.registered_image_ids.end(), id);
    }
    if (!state.IsPlaced(id) && !in_model) result->unbridged.push_back(name);
  }
}

// Intrinsics as refined by the models where they have them (largest model first), else the database's.
colmap::Camera BestCamera(colmap::camera_t camera_id, const std::vector<SparseModel>& models,
                          const colmap::Database& database) {
  for (const SparseModel& model : models) {
    if (model.reconstruction.ExistsCamera(camera_id)) return model.reconstruction.Camera(camera_id);
  }
  return database.ReadCamera(camera_id);
}

// Each placed model's own points, carried into the bridged frame by its placement, on the images that model
// placed: the triangulation after bridging then only adds what the bridges allow (tracks across), instead of
// re-triangulating every model. A model whose images do not hold the database's keypoints (it was made from
// another database) keeps no points.
void CarryModelPoints(const BridgePlacementState& state, colmap::Reconstruction* reconstruction) {
  std::unordered_map<ImageId, const SparseModel*> placer;
  for (const PlacedModelFrame& frame : state.placed_frames()) {
    for (const ImageId id : frame.model->registered_image_ids) placer.emplace(id, frame.model);
  }
  for (const PlacedModelFrame& frame : state.placed_frames()) {
    const colmap::Reconstruction& model = frame.model->reconstruction;
    const bool same_keypoints =
        std::all_of(frame.model->registered_image_ids.begin(), frame.model->registered_image_ids.end(),
                    [&](ImageId id) {
                      return reconstruction->Image(id).NumPoints2D() == model.Image(id).NumPoints2D();
                    });
    if (!same_keypoints) continue;
    for (const auto& [point_id, point] : model.Points3D()) {
      colmap::Track track;
      for (const colmap::TrackElement& element : point.Track().Elements()) {
        if (placer.at(element.image_id) == frame.model) track.AddElement(element);
      }
      if (track.Length() < 2) continue;
      reconstruction->AddPoint3D(frame.scale * frame.rotation * point.XYZ() + frame.offset, track, point.Color());
    }
  }
}

// The placed cameras, with the database's keypoints and the placed models' points.
void BuildReconstruction(const std::string& database_path, const BridgePlacementState& state, BridgingResult* result) {
  const colmap::Database database = OpenDatabaseForReading(database_path);
  colmap::Reconstruction& reconstruction = result->reconstruction;
  std::vector<ImageId> ids;
  for (const auto& [id, pose] : state.placed()) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  for (const ImageId id : ids) {
    colmap::Image image = database.ReadImage(id);
    if (!reconstruction.ExistsCamera(image.CameraId())) {
      reconstruction.AddCamera(BestCamera(image.CameraId(), state.models(), database));
    }
    image.SetPoints2D(colmap::FeatureKeypointsToPointsVector(database.ReadKeypoints(id)));
    const PlacedPose& pose = state.placed().at(id);
    image.SetQvec(QuaternionFromRotationMatrix(pose.cam_from_world));
    image.SetTvec(-pose.cam_from_world * pose.center);
    reconstruction.AddImage(image);
    reconstruction.RegisterImage(id);
  }
  CarryModelPoints(state, &reconstruction);
  double spread = 0.0;
  for (const auto& [id, pose] : state.placed()) {
    spread = std::max(spread, (pose.center - state.placed().begin()->second.center).norm());
  }
  result->all_co_located = spread < 1e-9;
}

// Without a sparse model the only placement is a pure rotation about one centre (a tripod or a panorama
// head). A failed mapper on a scene with baseline must not become a model whose every image is "registered",
// so it is refused unless COLMAP's verification saw (almost) no baseline.
constexpr double kMinPureRotationFraction = 0.9;

void RequirePureRotationScene(const std::string& database_path, const std::string& models_path) {
  int with_rotation = 0, pure_rotation = 0;
  for (const TwoViewPair& pair : ReadTwoViewPairs(database_path)) {
    if (!IsVerifiedPair(pair, kMinNumVerifiedInliers) || !HasMetricRotation(pair.config)) continue;
    ++with_rotation;
    pure_rotation += IsPureRotationConfiguration(pair.config);
  }
  if (with_rotation > 0 && pure_rotation >= kMinPureRotationFraction * with_rotation) return;
  throw std::runtime_error(
      models_path + ": holds no sparse model, and only " + std::to_string(pure_rotation) + " of the " +
      std::to_string(with_rotation) + " verified pairs of " + database_path +
      " are a pure rotation (PANORAMIC or PLANAR_OR_PANORAMIC; at least " +
      std::to_string(static_cast<int>(100 * kMinPureRotationFraction)) +
      " % are needed to place every camera at one centre): run the mapper first, or bridged_reconstructor");
}

// The images whose Manhattan frames can decide a bridge. A part is a model, or an image no model registered
// that the averaging rotated; only parts with an edge to another part are ever bridged. Of each, at most
// `max_per_part` images: those of the edges across first, then the others evenly spread.
std::vector<ImageId> ImagesForManhattanFrames(const std::vector<SparseModel>& models, const ViewGraph& graph,
                                              const RotationAveragingResult& rotations, int max_per_part) {
  std::unordered_map<ImageId, int64_t> part_of_image;
  std::map<int64_t, std::vector<ImageId>> images_of_part;
  for (size_t m = 0; m < models.size(); ++m) {
    for (const ImageId id : models[m].registered_image_ids) part_of_image.emplace(id, static_cast<int64_t>(m));
  }
  for (const auto& [id, rotation] : rotations.cam_from_world) {
    part_of_image.emplace(id, static_cast<int64_t>(models.size()) + id);
  }
  for (const auto& [id, part] : part_of_image) images_of_part[part].push_back(id);
  std::map<int64_t, std::set<ImageId>> across;
  for (const RelativeRotationEdge& edge : graph.edges) {
    const auto part1 = part_of_image.find(edge.image_id1), part2 = part_of_image.find(edge.image_id2);
    if (part1 == part_of_image.end() || part2 == part_of_image.end() || part1->second == part2->second) continue;
    across[part1->second].insert(edge.image_id1);
    across[part2->second].insert(edge.image_id2);
  }
  std::vector<ImageId> chosen;
  for (auto& [part, ends] : across) {
    std::vector<ImageId> part_chosen(ends.begin(), ends.end());
    if (static_cast<int>(part_chosen.size()) > max_per_part) part_chosen.resize(max_per_part);
    std::vector<ImageId>& images = images_of_part.at(part);
    std::sort(images.begin(), images.end());
    const size_t room = max_per_part - part_chosen.size();
    for (size_t k = 0; k < room && k < images.size(); ++k) {
      const ImageId id = images[k * images.size() / std::min(room, images.size())];
      if (!ends.count(id)) part_chosen.push_back(id);
    }
    chosen.insert(chosen.end(), part_chosen.begin(), part_chosen.end());
  }
  std::sort(chosen.begin(), chosen.end());
  return chosen;
}

std::unordered_map<ImageId, ManhattanFrameEstimate> EstimateFramesOfImages(const std::string& database_path,
                                                                           const std::string& image_path,
                                                                           const std::vector<SparseModel>& models,
                                                                           const BridgingResult& result,
                                                                           const ImageManhattanFrameOptions& options) {
  const colmap::Database database = OpenDatabaseForReading(database_path);
  std::vector<ImageToAnalyze> images;
  for (const ImageId id :
       ImagesForManhattanFrames(models, result.graph, result.rotations, options.max_images_per_part)) {
    const colmap::Image image = database.ReadImage(id);
    images.push_back({id, (std::filesystem::path(image_path) / image.Name()).string(),
                      BestCamera(image.CameraId(), models, database)});
  }
  return EstimateImageManhattanFrames(images, options);
}

}  // namespace

void ModelBridgingOptions::Check() const {
  view_graph.Check();
  rotation_averaging.Check();
  CheckOptionInRange("Bridging.min_pose_priors_per_model", min_pose_priors_per_model, 2,
                     std::numeric_limits<int>::max());
  decision.Check();
  weak_matches.Check();
  manhattan.Check();
}

const char* PlacementMethodName(PlacementMethod method) {
  switch (method) {
    case PlacementMethod::kReference:
      return "reference";
    case PlacementMethod::kPosePriors:
      return "pose_priors";
    case PlacementMethod::kWeakMatches:
      return "weak_matches";
    case PlacementMethod::kCoLocatedBridge:
      return "co_located_bridge";
    case PlacementMethod::kRotationOnly:
      return "rotation_only";
  }
  return "?";
}

BridgingResult BridgeModels(const std::string& database_path, const std::string& models_path,
                            const std::string& image_path, const ModelBridgingOptions& options) {
  std::vector<SparseModel> models =
      ReadModelsOfDatabase(models_path, ReadDatabaseImageNames(database_path), database_path);
  std::stable_sort(models.begin(), models.end(), [](const SparseModel& a, const SparseModel& b) {
    return a.registered_image_ids.size() > b.registered_image_ids.size();
  });
  if (models.empty()) RequirePureRotationScene(database_path, models_path);
  BridgingResult result;
  result.graph = BuildViewGraph(database_path, models, options.view_graph);
  if (result.graph.edges.empty()) {
    throw std::runtime_error(database_path + ": the view graph has no edges (no verified pairs, models or priors)");
  }
  result.rotations =
      AverageRotations(result.graph.edges, options.rotation_averaging, result.graph.reference_cam_from_world);
  if (options.use_manhattan_frames && !image_path.empty()) {
    result.image_frames =
        EstimateFramesOfImages(database_path, image_path, models, result, options.manhattan);
  }
  BridgeDecisionOptions decision_options = options.decision;
  decision_options.pooled_frame = options.manhattan.frame;
  BridgePlacementState state(std::move(models), decision_options, &result);
  if (state.models().empty()) {
    PlaceRotationOnly(&state);
  } else {
    if (!(options.use_pose_priors && PlaceByPosePriors(database_path, options.min_pose_priors_per_model, &state))) {
      PlaceRemainingModels(database_path, options, &state);
    }
    PlaceUnregisteredImages(&state);
  }
  ListUnbridged(state, &result);
  result.reference_only =
      result.placements.size() == 1 && result.placements.front().method == PlacementMethod::kReference;
  if (result.reference_only) {
    result.reconstruction = state.models().front().reconstruction;
  } else {
    BuildReconstruction(database_path, state, &result);
  }
  return result;
}

nlohmann::json BridgesToJson(const BridgingResult& result) {
  nlohmann::json placements = nlohmann::json::array();
  for (const BridgePlacement& placement : result.placements) {
    nlohmann::json entry = {{"what", placement.subject},
                            {"num_images", placement.image_ids.size()},
                            {"method", PlacementMethodName(placement.method)},
                            {"confidence", placement.confidence},
                            {"scale", placement.scale}};
    if (placement.bridge_edge >= 0) {
      const RelativeRotationEdge& edge = result.graph.edges[placement.bridge_edge];
      entry["bridge"] = {{"image1", result.graph.image_names.at(edge.image_id1)},
                         {"image2", result.graph.image_names.at(edge.image_id2)},
                         {"source", EdgeSourceName(edge.source)},
                         {"sigma_deg", RadToDeg(edge.sigma_rad)},
                         {"residual_deg", result.rotations.edge_residual_deg[placement.bridge_edge]}};
    }
    if (placement.method == PlacementMethod::kWeakMatches) {
      const WeakMatchBridge& weak = placement.weak_match;
      entry["weak_matches"] = {{"image1", result.graph.image_names.at(weak.candidate_image)},
                               {"image2", result.graph.image_names.at(weak.anchor_image)},
                               {"matches", weak.num_matches},
                               {"inliers", weak.num_inliers},
                               {"inliers_with_placed_points", weak.num_anchor_points},
                               {"inliers_with_own_points", weak.num_candidate_points}};
      if (weak.num_anchor_points == 0 || weak.num_candidate_points == 0) {
        entry["approximation"] =
            "one side of the matches has no 3-D points: scale from the ratio of median scene depths";
      }
    }
    if (placement.method == PlacementMethod::kCoLocatedBridge) {
      entry["approximation"] = placement.image_ids.size() == 1
                                   ? "the image assumed to share its bridge neighbour's centre"
                                   : "bridge cameras assumed to share a centre; scale from the ratio of median "
                                     "scene depths";
    } else if (placement.method == PlacementMethod::kRotationOnly) {
      entry["approximation"] = "all cameras assumed to share one centre (pure rotation)";
    }
    placements.push_back(entry);
  }
  nlohmann::json contradicted = nlohmann::json::array();
  for (const ContradictedPrior& prior : result.graph.contradicted_priors) {
    contradicted.push_back({{"image1", result.graph.image_names.at(prior.image_id1)},
                            {"image2", result.graph.image_names.at(prior.image_id2)},
                            {"axis_angle_deg", prior.axis_angle_deg},
                            {"half_fov_deg", prior.half_fov_deg},
                            {"matched", prior.matching_tried},
                            {"verified_inliers", prior.num_inliers}});
  }
  nlohmann::json image_frames = nlohmann::json::array();
  std::vector<ImageId> framed_ids;
  for (const auto& [id, estimate] : result.image_frames) framed_ids.push_back(id);
  std::sort(framed_ids.begin(), framed_ids.end());
  for (const ImageId id : framed_ids) {
    const ManhattanFrameEstimate& estimate = result.image_frames.at(id);
    nlohmann::json entry = {{"image", result.graph.image_names.at(id)},
                            {"found", estimate.found},
                            {"segments", estimate.num_input_segments},
                            {"segments_per_direction", estimate.num_segments},
                            {"inlier_length_fraction", estimate.inlier_length_fraction}};
    if (estimate.found) {
      const QuaternionWxyz q = QuaternionFromRotationMatrix(estimate.cam_from_frame);
      entry["cam_from_frame_qvec"] = {q[0], q[1], q[2], q[3]};
    } else {
      entry["failure"] = estimate.failure;
    }
    image_frames.push_back(entry);
  }
  return {{"verdict", BridgingVerdict(result)},
          {"contradicted_network_priors", contradicted},
          {"manhattan_frames", image_frames},
          {"all_bridged", result.bridges.AllBridged()},
          {"num_images", result.reconstruction.NumRegImages()},
          {"decisions", BridgeDecisionsToJson(result.bridges, result.graph)},
          {"placements", placements},
          {"unbridged", result.unbridged},
          {"rotation_only", result.all_co_located}};
}

std::string BridgingVerdict(const BridgingResult& result) {
  const BridgeDecisions& bridges = result.bridges;
  std::vector<std::string> refused, forced;
  for (size_t g = 0; g < bridges.groups.size(); ++g) {
    const BridgeDecision& decision = bridges.decisions[g];
    const std::string what = bridges.groups[g].subject + " (" + std::to_string(bridges.groups[g].image_ids.size()) +
                             " images): " + decision.reason;
    if (!IsInBridgedModel(decision.verdict)) refused.push_back(what);
    if (decision.verdict == BridgeVerdict::kForced) forced.push_back(what);
  }
  const auto join = [](const std::vector<std::string>& parts) {
    std::string text;
    for (const std::string& part : parts) text += (text.empty() ? "" : "; ") + part;
    return text;
  };
  const std::string parts = std::to_string(bridges.groups.size()) + " parts";
  if (!refused.empty()) {
    return "not bridged: " + std::to_string(refused.size()) + " of " + parts + " kept apart — " + join(refused);
  }
  if (!forced.empty()) return "bridged by force: " + join(forced);
  if (bridges.groups.size() <= 1) return "nothing to bridge: the images form one part";
  return "bridged: " + parts + " into one model of " + std::to_string(result.reconstruction.NumRegImages()) + " images";
}

void PrintPlacements(const BridgingResult& result, std::ostream& out) {
  out << BridgingVerdict(result) << "\n";
  out << "  decision    | images | pairs | agree | sigma deg | what\n";
  for (size_t g = 0; g < result.bridges.groups.size(); ++g) {
    const BridgeDecision& decision = result.bridges.decisions[g];
    out << "  " << std::left << std::setw(11) << BridgeVerdictName(decision.verdict) << std::right << " | "
        << std::setw(6) << result.bridges.groups[g].image_ids.size() << " | " << std::setw(5)
        << decision.consensus.num_pairs << " | " << std::setw(5) << decision.consensus.num_inliers << " | "
        << std::setw(9) << std::fixed << std::setprecision(2)
        << (decision.verdict == BridgeVerdict::kReference || decision.pair_edges.empty() ? 0.0 : decision.sigma_deg)
        << " | " << result.bridges.groups[g].subject << "\n";
    if (decision.has_manhattan && !decision.manhattan.status.empty()) {
      out << "              Manhattan frames: " << decision.manhattan.status << "\n";
    }
  }
  out << "Bridged model: " << result.reconstruction.NumRegImages() << " images\n";
  out << "  placement          | images | confidence |  scale | what\n";
  for (const BridgePlacement& placement : result.placements) {
    out << "  " << std::left << std::setw(18) << PlacementMethodName(placement.method) << std::right << " | "
        << std::setw(6) << placement.image_ids.size() << " | " << std::setw(10) << std::fixed << std::setprecision(2)
        << placement.confidence << " | " << std::setw(6) << std::setprecision(3) << placement.scale << " | "
        << placement.subject;
    if (placement.bridge_edge >= 0) {
      const RelativeRotationEdge& edge = result.graph.edges[placement.bridge_edge];
      out << " (bridge " << result.graph.image_names.at(edge.image_id1) << " -- "
          << result.graph.image_names.at(edge.image_id2) << ", " << EdgeSourceName(edge.source) << ")";
    }
    out << "\n";
  }
  for (const std::string& what : result.unbridged) out << "  not bridged: " << what << "\n";
}

}  // namespace colmapx
