#include "plugin/sfm/bridge_vote_calibration.h"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/comma_list.h"
#include "common/number_format.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "model/pair_manifest.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/prediction_table.h"

namespace colmapx {
namespace {

// The manifest's rotation must be the one its crop views give, else the world frame below is not the truth's.
constexpr double kMaxViewDisagreementDeg = 0.01;

std::set<OverlapClass> ParseClasses(const std::string& classes) {
  std::set<OverlapClass> parsed;
  for (const std::string& name : SplitCommas(classes)) parsed.insert(OverlapClassFromName(name));
  if (parsed.empty()) throw std::invalid_argument("--classes: no overlap class");
  return parsed;
}

std::map<std::string, PairPrediction> PredictionsByPair(const std::string& path) {
  std::map<std::string, PairPrediction> by_pair;
  std::set<std::string> methods;
  for (const PairPrediction& prediction : ReadPredictionTable(path)) {
    methods.insert(prediction.method);
    by_pair[prediction.pair_id] = prediction;
  }
  if (methods.size() != 1) {
    throw std::runtime_error(path + ": predictions of " + std::to_string(methods.size()) +
                             " methods; the vote is calibrated for one network (rotation_model_evaluator "
                             "without --baselines)");
  }
  return by_pair;
}

}  // namespace

void BridgeVoteCalibrationOptions::Check() const {
  ParseClasses(classes);
  CheckOptionInRange("max_pairs", max_pairs, 1, kMaxSimulatedBridgePairs);
  CheckOptionPositive("candidate_sigma_deg", candidate_sigma_deg);
  CheckOptionInRange("crop_fov_deg", crop_fov_deg, 1.0, 179.0);
  const std::vector<double> weights = ParseCommaSeparatedNumbers("weights_to_try", weights_to_try);
  if (weights.empty()) throw std::invalid_argument("--weights_to_try: no weight");
  for (const double weight : weights) CheckOptionInRange("weights_to_try", weight, 0.0, 1.0);
  vote.Check();
}

BridgeVoteCalibration CalibrateBridgeVote(const std::string& manifest_path, const std::string& predictions_path,
                                          const BridgeVoteCalibrationOptions& options) {
  options.Check();
  const std::set<OverlapClass> classes = ParseClasses(options.classes);
  const std::map<std::string, PairPrediction> predictions = PredictionsByPair(predictions_path);
  BridgeVoteCalibration calibration;
  calibration.method = predictions.begin()->second.method;

  std::map<std::string, SimulatedBridgeScene> scenes;
  for (const PairRecord& pair : ReadPairManifest(manifest_path)) {
    if (!classes.count(pair.overlap)) continue;
    const auto prediction = predictions.find(pair.pair_id);
    if (prediction == predictions.end()) {
      throw std::runtime_error(predictions_path + ": no prediction for pair " + pair.pair_id + " of " + manifest_path);
    }
    if (!prediction->second.has_estimate) continue;
    const Eigen::Matrix3d cam1_from_world = CropCamFromPanorama(pair.view1);
    const Eigen::Matrix3d cam2_from_world = CropCamFromPanorama(pair.view2);
    if (GeodesicErrorDeg(RelativeRotation(cam1_from_world, cam2_from_world),
                         RotationMatrixFromQuaternion(pair.cam2_from_cam1)) > kMaxViewDisagreementDeg) {
      throw std::runtime_error(manifest_path + ": pair " + pair.pair_id +
                               ": its rotation is not the one its crop views give (pairs of two viewpoints?)");
    }
    const Eigen::Matrix3d estimate = RotationMatrixFromQuaternion(prediction->second.cam2_from_cam1);
    if (OpticalAxisAngleDeg(estimate) < 0.5 * options.crop_fov_deg) {
      ++calibration.num_left_out;
      continue;
    }
    CrossPairRotation simulated;
    simulated.b_from_a = ModelToModelRotation(cam1_from_world, estimate, cam2_from_world);
    simulated.sigma_rad = DegToRad(prediction->second.sigma_deg);
    simulated.source = EdgeSource::kRotationPrior;
    simulated.from_network = true;
    simulated.pair_angle_deg = RotationAngleDeg(estimate);
    SimulatedBridgeScene& scene = scenes[pair.panorama_id];
    scene.name = pair.panorama_id;
    scene.pairs.push_back(simulated);
    ++calibration.num_pairs;
  }
  if (scenes.empty()) throw std::runtime_error(manifest_path + ": no pair of the classes " + options.classes);
  std::vector<SimulatedBridgeScene> scene_list;
  for (auto& [name, scene] : scenes) scene_list.push_back(std::move(scene));
  calibration.num_scenes = static_cast<int>(scene_list.size());

  VoteReliabilityOptions reliability_options;
  reliability_options.candidates = QuarterTurnsAbout(CropUpInCamera(CropView{}));
  reliability_options.candidate_sigma_deg = options.candidate_sigma_deg;
  reliability_options.max_pairs = options.max_pairs;
  reliability_options.vote = options.vote;
  const double default_weight = CandidateVoteOptions().no_overlap_prior_weight;
  std::vector<double> weights = ParseCommaSeparatedNumbers("weights_to_try", options.weights_to_try);
  if (std::find(weights.begin(), weights.end(), default_weight) == weights.end()) weights.push_back(default_weight);
  for (const double weight : weights) {
    reliability_options.vote.no_overlap_prior_weight = weight;
    calibration.reliabilities.push_back(MeasureVoteReliability(scene_list, reliability_options));
    if (calibration.reliabilities.back().num_decisive_wrong == 0) {
      calibration.largest_safe_weight = std::max(calibration.largest_safe_weight, weight);
    }
  }

  calibration.default_index =
      static_cast<size_t>(std::find(weights.begin(), weights.end(), default_weight) - weights.begin());
  std::ostringstream md;
  md << "Simulated bridges of " << calibration.method << ": " << calibration.num_pairs << " " << options.classes
     << " pairs of " << calibration.num_scenes << " panoramas (" << manifest_path << "; " << calibration.num_left_out
     << " more left out: their priors claim overlap that matching would verify), every subset of up to "
     << options.max_pairs << " pairs of a panorama voting among the 4 quarter turns (candidate sigma "
     << FixedDecimals(options.candidate_sigma_deg, 1) << " deg); columns: the weight of network priors that "
     << "claim no overlap (those that claim small overlap: weight "
     << FixedDecimals(options.vote.small_overlap_prior_weight, 2)
     << "); cells: votes, the winner's mean p, the share whose winner is right.\n\n"
     << VoteReliabilityMarkdown(calibration.reliabilities) << "\n";
  if (calibration.largest_safe_weight < 0) {
    md << "Every weight tried leaves a decisive vote wrong.\n";
  } else {
    md << "Largest weight at which no decisive vote is wrong: **" << FixedDecimals(calibration.largest_safe_weight, 2)
       << "** (the bridger's --Bridging.no_overlap_prior_weight is " << FixedDecimals(default_weight, 2) << ").\n";
  }
  calibration.markdown = md.str();
  return calibration;
}

}  // namespace colmapx
