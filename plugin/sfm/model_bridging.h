// Bridging: sparse models that share no images, joined into one reconstruction — where the evidence
// supports it. Rotation averaging over the view graph (two-view geometries, the models' poses, rotation
// priors) rotates the images no model registered; which models and image groups are bridged, and with
// which rotation, is decided per bridge from every image pair across it (bridge_decisions.h): a bridge
// whose consensus rotation is too uncertain or disputed is refused and its part left out, with the reason.
// Position and scale of each bridged model, in this order of preference:
//   1. pose priors: images.prior_tx/ty/tz of at least two images in every model put all of them in the
//      priors' frame (scale and translation by least squares; the rotation stays the averaged one);
//   2. weak matches (weak_match_bridging.h): raw feature matches between one of the model's images and a
//      placed image give the direction between them (the rotation is known), the placed model's points
//      its length and the model's own points its scale;
//   3. co-located bridge (an approximation, reported as such): the two images of the chosen bridge edge
//      share a camera centre, and the model's scale is set so that its median scene depth matches the
//      reference model's.
// The bridge edge of a model is the edge linking it to the already placed part whose images are closest
// in name order (sequential captures turn on the spot between neighbouring frames), then the most
// certain. Bridged images that no model registered are placed with their best-linked placed neighbour
// under the same co-located assumption; with no model at all (pure rotation captures) every image shares
// one centre and the result is a rotation-only model.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/reconstruction.h"
#include "plugin/sfm/bridge_decisions.h"
#include "plugin/sfm/image_manhattan_frames.h"
#include "plugin/sfm/view_graph.h"
#include "plugin/sfm/weak_match_bridging.h"
#include "priors/rotation_averaging.h"

namespace colmapx {

struct ModelBridgingOptions {
  ViewGraphOptions view_graph;
  RotationAveragingOptions rotation_averaging;
  BridgeDecisionOptions decision;
  bool use_pose_priors = true;
  int min_pose_priors_per_model = 2;
  bool use_weak_matches = true;
  WeakMatchOptions weak_matches;
  // Manhattan frames of the images (line segments at full resolution) give each bridge its candidate
  // rotations (bridge_decisions.h).
  bool use_manhattan_frames = true;
  ImageManhattanFrameOptions manhattan;
  // After triangulation, a bundle adjustment of the bridged model with the rotation priors that survived
  // averaging (RefineBridgedModel).
  bool bundle_adjust = true;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

enum class PlacementMethod { kReference, kPosePriors, kWeakMatches, kCoLocatedBridge, kRotationOnly };
const char* PlacementMethodName(PlacementMethod method);

struct BridgePlacement {
  std::string subject;  // a model path, or an image name for an image no model registered
  std::vector<ImageId> image_ids;
  PlacementMethod method = PlacementMethod::kReference;
  double confidence = 1.0;     // 1: measured; lower: an assumption
  double scale = 1.0;          // applied to the model
  int bridge_edge = -1;        // index into the view graph's edges, -1 for none
  WeakMatchBridge weak_match;  // for kWeakMatches: the image pair and its evidence
};

struct BridgingResult {
  // The placed poses and the placed models' own points: triangulate and adjust next, unless reference_only.
  colmap::Reconstruction reconstruction;
  std::vector<BridgePlacement> placements;
  std::vector<std::string> unbridged;  // models or images left out (refused, or no link to the reference)
  ViewGraph graph;
  RotationAveragingResult rotations;
  std::unordered_map<ImageId, ManhattanFrameEstimate> image_frames;  // empty without Manhattan frames
  BridgeDecisions bridges;
  bool all_co_located = false;  // every camera at one centre: nothing to triangulate
  // Nothing joined the reference model: `reconstruction` is that model as it was read, points included.
  bool reference_only = false;
};

// `image_path`: the images' folder, for their Manhattan frames; empty: no Manhattan frames. Throws
// std::runtime_error naming the file and the problem.
BridgingResult BridgeModels(const std::string& database_path, const std::string& models_path,
                            const std::string& image_path, const ModelBridgingOptions& options);

nlohmann::json BridgesToJson(const BridgingResult& result);

// One line a user reads first: "bridged: ...", "not bridged: ..." with the reasons, or "bridged by force: ...".
std::string BridgingVerdict(const BridgingResult& result);

// The placements as a table, and what was left out.
void PrintPlacements(const BridgingResult& result, std::ostream& out);

}  // namespace colmapx
