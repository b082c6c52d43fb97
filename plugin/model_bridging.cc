#include "plugin/model_bridging.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include <Eigen/SVD>

#include "base/database.h"
#include "feature/utils.h"
#include "priors/rotation_conventions.h"

namespace colmapx {
namespace {

constexpr double kCoLocatedConfidence = 0.3;   // assumption: the bridge cameras share a centre
constexpr double kUnregisteredConfidence = 0.2;  // assumption, for a single image

struct PlacedPose {
  Eigen::Matrix3d cam_from_world;
  Eigen::Vector3d center;
};

Eigen::Matrix3d ProjectToRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Median depth of the model's points in the first image that observes each: the scene's scale.
double MedianSceneDepth(const colmap::Reconstruction& reconstruction) {
  std::vector<double> depths;
  for (const auto& [point_id, point] : reconstruction.Points3D()) {
    const colmap::Image& image = reconstruction.Image(point.Track().Elements().front().image_id);
    const double depth = (image.RotationMatrix() * point.XYZ() + image.Tvec()).z();
    if (depth > 0) depths.push_back(depth);
  }
  if (depths.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  return depths[depths.size() / 2];
}

// The rotation A taking the model's world to the reference world: R_avg = R_model * A^T for its images.
Eigen::Matrix3d ModelToReferenceRotation(const SparseModel& model, const RotationAveragingResult& rotations) {
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (const ImageId id : model.registered_image_ids) {
    sum += rotations.cam_from_world.at(id).transpose() * model.reconstruction.Image(id).RotationMatrix();
  }
  return ProjectToRotation(sum);
}

class Bridger {
 public:
  Bridger(const std::string& database_path, const ModelBridgingOptions& options)
      : database_path_(database_path), options_(options) {}

  BridgingResult Run(const std::string& models_path) {
    const std::map<ImageId, std::string> names = ReadDatabaseImageNames(database_path_);
    models_ = ReadModelsOfDatabase(models_path, names, database_path_);
    std::stable_sort(models_.begin(), models_.end(), [](const SparseModel& a, const SparseModel& b) {
      return a.registered_image_ids.size() > b.registered_image_ids.size();
    });
    result_.graph = BuildViewGraph(database_path_, models_, options_.view_graph);
    if (result_.graph.edges.empty()) {
      throw std::runtime_error(database_path_ + ": the view graph has no edges (no verified pairs, models or priors)");
    }
    result_.rotations =
        AverageRotations(result_.graph.edges, options_.rotation_averaging, result_.graph.reference_cam_from_world);
    std::vector<std::string> sorted_names;
    for (const auto& [id, name] : names) sorted_names.push_back(name);
    std::sort(sorted_names.begin(), sorted_names.end());
    for (const auto& [id, name] : names) {
      name_rank_[id] = std::lower_bound(sorted_names.begin(), sorted_names.end(), name) - sorted_names.begin();
    }

    if (models_.empty()) {
      PlaceRotationOnly();
    } else {
      reference_component_ = ComponentOf(models_.front().registered_image_ids.front());
      if (!(options_.use_pose_priors && PlaceByPosePriors())) PlaceByCoLocatedBridges();
      PlaceUnregisteredImages();
    }
    ListUnbridged();
    BuildReconstruction();
    return std::move(result_);
  }

 private:
  int ComponentOf(ImageId id) const {
    const auto& component_of = result_.rotations.components.component_of;
    const auto it = component_of.find(id);
    return it == component_of.end() ? -1 : it->second;
  }

  bool InReferenceComponent(const SparseModel& model) const {
    return reference_component_ >= 0 && ComponentOf(model.registered_image_ids.front()) == reference_component_;
  }

  void PlaceModel(const SparseModel& model, const Eigen::Matrix3d& A, double scale, const Eigen::Vector3d& offset,
                  BridgePlacement placement) {
    for (const ImageId id : model.registered_image_ids) {
      if (placed_.count(id)) continue;  // an image in two models keeps its first placement
      const colmap::Image& image = model.reconstruction.Image(id);
      placed_[id] = {image.RotationMatrix() * A.transpose(), scale * A * image.ProjectionCenter() + offset};
      placement.image_ids.push_back(id);
    }
    placement.what = model.path;
    placement.scale = scale;
    result_.placements.push_back(placement);
    placed_models_.push_back(&model);
    placed_frames_.push_back({&model, A, scale, offset});
  }

  void PlaceRotationOnly() {
    if (result_.rotations.components.components.empty()) return;
    BridgePlacement placement;
    placement.what = "all images (no sparse model: pure rotation about one centre)";
    placement.method = PlacementMethod::kRotationOnly;
    placement.confidence = kCoLocatedConfidence;
    for (const ImageId id : result_.rotations.components.components.front()) {
      placed_[id] = {result_.rotations.cam_from_world.at(id), Eigen::Vector3d::Zero()};
      placement.image_ids.push_back(id);
    }
    result_.placements.push_back(placement);
  }

  // All models of the reference component in the frame of the images' position priors.
  bool PlaceByPosePriors() {
    if (reference_component_ < 0) return false;  // the reference model has no edge: nothing to align
    colmap::Database database(database_path_);
    std::vector<std::pair<const SparseModel*, std::vector<std::pair<ImageId, Eigen::Vector3d>>>> with_priors;
    for (const SparseModel& model : models_) {
      if (!InReferenceComponent(model)) continue;
      std::vector<std::pair<ImageId, Eigen::Vector3d>> priors;
      for (const ImageId id : model.registered_image_ids) {
        const Eigen::Vector3d prior = database.ReadImage(id).TvecPrior();
        if (prior.allFinite()) priors.emplace_back(id, prior);
      }
      if (static_cast<int>(priors.size()) < options_.min_pose_priors_per_model) return false;
      with_priors.emplace_back(&model, priors);
    }
    for (const auto& [model, priors] : with_priors) {
      // Least squares for s, b in P = s A C + b; the rotation A stays the averaged one.
      const Eigen::Matrix3d A = ModelToReferenceRotation(*model, result_.rotations);
      Eigen::Vector3d mean_x = Eigen::Vector3d::Zero(), mean_p = Eigen::Vector3d::Zero();
      std::vector<Eigen::Vector3d> xs;
      for (const auto& [id, p] : priors) {
        xs.push_back(A * model->reconstruction.Image(id).ProjectionCenter());
        mean_x += xs.back();
        mean_p += p;
      }
      mean_x /= xs.size();
      mean_p /= xs.size();
      double numerator = 0.0, denominator = 0.0;
      for (size_t k = 0; k < xs.size(); ++k) {
        numerator += (xs[k] - mean_x).dot(priors[k].second - mean_p);
        denominator += (xs[k] - mean_x).squaredNorm();
      }
      if (denominator <= 0.0 || numerator <= 0.0) return false;  // co-located priors fix no scale
      BridgePlacement placement;
      placement.method = PlacementMethod::kPosePriors;
      const double scale = numerator / denominator;
      PlaceModel(*model, A, scale, mean_p - scale * mean_x, placement);
    }
    return true;
  }

  // The edge to use as a bridge: nearest in name order, then most certain.
  int BestBridgeEdge(const std::function<bool(ImageId)>& is_candidate, ImageId* candidate_image,
                     ImageId* placed_image) const {
    int best = -1;
    std::pair<long, double> best_key;
    const auto& edges = result_.graph.edges;
    for (size_t e = 0; e < edges.size(); ++e) {
      if (!result_.rotations.edge_is_inlier[e]) continue;
      for (const bool forward : {true, false}) {
        const ImageId candidate = forward ? edges[e].image_id2 : edges[e].image_id1;
        const ImageId placed = forward ? edges[e].image_id1 : edges[e].image_id2;
        if (!placed_.count(placed) || placed_.count(candidate) || !is_candidate(candidate)) continue;
        const std::pair<long, double> key(std::labs(name_rank_.at(candidate) - name_rank_.at(placed)),
                                          edges[e].sigma_rad);
        if (best < 0 || key < best_key) {
          best = static_cast<int>(e);
          best_key = key;
          *candidate_image = candidate;
          *placed_image = placed;
        }
      }
    }
    return best;
  }

  static double DepthRatioScale(const SparseModel& model, double reference_depth) {
    const double depth = MedianSceneDepth(model.reconstruction);
    return std::isfinite(depth) && std::isfinite(reference_depth) ? reference_depth / depth : 1.0;
  }

  // The unplaced model with the best weak-match bridge to the placed models, placed; false when none has one.
  bool PlaceByWeakMatches(const std::unordered_map<ImageId, const SparseModel*>& unplaced_model_of,
                          double reference_depth) {
    std::vector<const SparseModel*> candidates;
    for (const auto& [id, model] : unplaced_model_of) {
      if (std::find(candidates.begin(), candidates.end(), model) == candidates.end()) candidates.push_back(model);
    }
    std::sort(candidates.begin(), candidates.end(), [](const SparseModel* a, const SparseModel* b) { return a->path < b->path; });
    const colmap::Database database(database_path_);
    WeakMatchBridge best;
    for (const SparseModel* model : candidates) {
      WeakMatchBridge bridge =
          FindWeakMatchBridge(database, *model, ModelToReferenceRotation(*model, result_.rotations),
                              DepthRatioScale(*model, reference_depth), placed_frames_, options_.weak_matches);
      if (bridge.found && (!best.found || bridge.num_inliers > best.num_inliers)) best = bridge;
    }
    if (!best.found) return false;
    BridgePlacement placement;
    placement.method = PlacementMethod::kWeakMatches;
    placement.confidence = best.confidence;
    placement.weak_match = best;
    PlaceModel(*best.frame.model, best.frame.A, best.frame.scale, best.frame.offset, placement);
    return true;
  }

  void PlaceByCoLocatedBridges() {
    const SparseModel& reference = models_.front();
    BridgePlacement placement;
    PlaceModel(reference, Eigen::Matrix3d::Identity(), 1.0, Eigen::Vector3d::Zero(), placement);
    const double reference_depth = MedianSceneDepth(reference.reconstruction);
    while (true) {
      std::unordered_map<ImageId, const SparseModel*> unplaced_model_of;
      for (const SparseModel& model : models_) {
        if (!InReferenceComponent(model) ||
            std::find(placed_models_.begin(), placed_models_.end(), &model) != placed_models_.end()) {
          continue;
        }
        for (const ImageId id : model.registered_image_ids) unplaced_model_of.emplace(id, &model);
      }
      if (options_.use_weak_matches && PlaceByWeakMatches(unplaced_model_of, reference_depth)) continue;
      ImageId candidate = 0, anchor = 0;
      const int edge = BestBridgeEdge([&](ImageId id) { return unplaced_model_of.count(id) > 0; }, &candidate,
                                      &anchor);
      if (edge < 0) break;
      const SparseModel& model = *unplaced_model_of.at(candidate);
      const Eigen::Matrix3d A = ModelToReferenceRotation(model, result_.rotations);
      const double scale = DepthRatioScale(model, reference_depth);
      const Eigen::Vector3d offset =
          placed_.at(anchor).center - scale * A * model.reconstruction.Image(candidate).ProjectionCenter();
      BridgePlacement bridge;
      bridge.method = PlacementMethod::kCoLocatedBridge;
      bridge.confidence = kCoLocatedConfidence;
      bridge.bridge_edge = edge;
      PlaceModel(model, A, scale, offset, bridge);
    }
  }

  void PlaceUnregisteredImages() {
    const auto& names = result_.graph.image_names;
    while (true) {
      ImageId candidate = 0, anchor = 0;
      const int edge = BestBridgeEdge(
          [&](ImageId id) { return ComponentOf(id) == reference_component_ && !placed_.count(id); }, &candidate,
          &anchor);
      if (edge < 0) break;
      placed_[candidate] = {result_.rotations.cam_from_world.at(candidate), placed_.at(anchor).center};
      BridgePlacement placement;
      placement.what = names.at(candidate);
      placement.image_ids = {candidate};
      placement.method = PlacementMethod::kCoLocatedBridge;
      placement.confidence = kUnregisteredConfidence;
      placement.bridge_edge = edge;
      result_.placements.push_back(placement);
    }
  }

  void ListUnbridged() {
    for (const SparseModel& model : models_) {
      if (std::find(placed_models_.begin(), placed_models_.end(), &model) == placed_models_.end()) {
        result_.unbridged.push_back(model.path);
      }
    }
    for (const auto& [id, name] : result_.graph.image_names) {
      bool in_model = false;
      for (const SparseModel& model : models_) {
        in_model |= std::binary_search(model.registered_image_ids.begin(), model.registered_image_ids.end(), id);
      }
      if (!placed_.count(id) && !in_model) result_.unbridged.push_back(name);
    }
  }

  // Intrinsics as refined by the models where they have them (largest model first), else the database's.
  colmap::Camera BestCamera(colmap::camera_t camera_id, const colmap::Database& database) const {
    for (const SparseModel& model : models_) {
      if (model.reconstruction.ExistsCamera(camera_id)) return model.reconstruction.Camera(camera_id);
    }
    return database.ReadCamera(camera_id);
  }

  void BuildReconstruction() {
    colmap::Database database(database_path_);
    colmap::Reconstruction& reconstruction = result_.reconstruction;
    std::vector<ImageId> ids;
    for (const auto& [id, pose] : placed_) ids.push_back(id);
    std::sort(ids.begin(), ids.end());
    for (const ImageId id : ids) {
      colmap::Image image = database.ReadImage(id);
      if (!reconstruction.ExistsCamera(image.CameraId())) {
        reconstruction.AddCamera(BestCamera(image.CameraId(), database));
      }
      image.SetPoints2D(colmap::FeatureKeypointsToPointsVector(database.ReadKeypoints(id)));
      const PlacedPose& pose = placed_.at(id);
      image.SetQvec(QuaternionFromRotationMatrix(pose.cam_from_world));
      image.SetTvec(-pose.cam_from_world * pose.center);
      reconstruction.AddImage(image);
      reconstruction.RegisterImage(id);
    }
    double spread = 0.0;
    for (const auto& [id, pose] : placed_) spread = std::max(spread, (pose.center - placed_.begin()->second.center).norm());
    result_.all_co_located = spread < 1e-9;
  }

  std::string database_path_;
  ModelBridgingOptions options_;
  std::vector<SparseModel> models_;
  BridgingResult result_;
  std::unordered_map<ImageId, long> name_rank_;
  std::unordered_map<ImageId, PlacedPose> placed_;
  std::vector<const SparseModel*> placed_models_;
  std::vector<PlacedModelFrame> placed_frames_;
  int reference_component_ = -1;
};

}  // namespace

const char* PlacementMethodName(PlacementMethod method) {
  switch (method) {
    case PlacementMethod::kReference: return "reference";
    case PlacementMethod::kPosePriors: return "pose_priors";
    case PlacementMethod::kWeakMatches: return "weak_matches";
    case PlacementMethod::kCoLocatedBridge: return "co_located_bridge";
    case PlacementMethod::kRotationOnly: return "rotation_only";
  }
  return "?";
}

BridgingResult BridgeModels(const std::string& database_path, const std::string& models_path,
                            const ModelBridgingOptions& options) {
  return Bridger(database_path, options).Run(models_path);
}

nlohmann::json BridgesToJson(const BridgingResult& result) {
  nlohmann::json placements = nlohmann::json::array();
  for (const BridgePlacement& placement : result.placements) {
    nlohmann::json entry = {{"what", placement.what},
                            {"num_images", placement.image_ids.size()},
                            {"method", PlacementMethodName(placement.method)},
                            {"confidence", placement.confidence},
                            {"scale", placement.scale}};
    if (placement.bridge_edge >= 0) {
      const RelativeRotationEdge& edge = result.graph.edges[placement.bridge_edge];
      entry["bridge"] = {{"image1", result.graph.image_names.at(edge.image_id1)},
                         {"image2", result.graph.image_names.at(edge.image_id2)},
                         {"source", EdgeSourceName(edge.source)},
                         {"sigma_deg", edge.sigma_rad * 180.0 / M_PI},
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
        entry["approximation"] = "one side of the matches has no 3-D points: scale from the ratio of median scene depths";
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
  return {{"num_images", result.reconstruction.NumRegImages()},
          {"placements", placements},
          {"unbridged", result.unbridged},
          {"rotation_only", result.all_co_located}};
}

}  // namespace colmapx
