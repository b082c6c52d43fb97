#include "model/method_comparison.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <random>
#include <sstream>
#include <stdexcept>

#include <torch/torch.h>

#include "common/atomic_file.h"
#include "common/comma_list.h"
#include "common/file_checks.h"
#include "common/file_digest.h"
#include "common/option_checks.h"
#include "common/threads.h"
#include "model/image_io.h"
#include "model/panorama_crops.h"
#include "model/panorama_pairs.h"
#include "model/quaternion_rows.h"
#include "model/rotation_calibration.h"
#include "model/rotation_estimator.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "model/shipped_weights.h"
#include "model/sift_rotation_baseline.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

// A method's prediction for one pair; sigma and disagreement NaN where it has none.
void AddPrediction(const PairRecord& pair, bool has_estimate, const QuaternionWxyz& prediction,
                   MethodPredictions* method, double sigma_deg = std::nan(""), double disagreement_deg = std::nan("")) {
  method->predictions.push_back(prediction);
  method->sigma_deg.push_back(sigma_deg);
  method->disagreement_deg.push_back(disagreement_deg);
  EvaluatedPair evaluated{pair.overlap, has_estimate, std::nan(""), {std::nan(""), std::nan("")}};
  if (has_estimate) {
    evaluated.error_deg = GeodesicErrorDeg(prediction, pair.cam2_from_cam1);
    evaluated.yaw_tilt = SplitErrorAboutUp(prediction, pair.cam2_from_cam1, CropUpInCamera(pair.view2));
  }
  method->evaluated.push_back(evaluated);
}

std::string PredictionsCsv(const std::vector<PairRecord>& pairs, const std::vector<MethodPredictions>& methods) {
  std::ostringstream out;
  out << "method,pair_id,overlap,has_estimate,qw,qx,qy,qz,error_deg,sigma_deg,swap_disagreement_deg,yaw_error_deg,"
         "tilt_error_deg\n"
      << std::setprecision(8);
  for (const MethodPredictions& m : methods) {
    for (size_t k = 0; k < pairs.size(); ++k) {
      const QuaternionWxyz& q = m.predictions[k];
      out << m.name << "," << pairs[k].pair_id << "," << OverlapClassName(pairs[k].overlap) << ","
          << m.evaluated[k].has_estimate << "," << q(0) << "," << q(1) << "," << q(2) << "," << q(3) << ","
          << m.evaluated[k].error_deg << "," << m.sigma_deg[k] << "," << m.disagreement_deg[k] << ","
          << m.evaluated[k].yaw_tilt.yaw_deg << "," << m.evaluated[k].yaw_tilt.tilt_deg << "\n";
    }
  }
  return out.str();
}

// `network_weights`: the network's resolved weights path, empty without the network.
std::vector<MethodPredictions> PredictWithEveryMethod(const std::vector<PairRecord>& pairs,
                                                      const std::string& network_weights,
                                                      const MethodComparisonOptions& options) {
  std::vector<MethodPredictions> methods;
  if (!network_weights.empty()) {
    methods = PredictWithNetwork(network_weights, pairs, PrecisionFromName(options.precision),
                                 options.manhattan_snap_max_sigmas);
  }
  for (const std::string& name : SplitCommas(options.comparison_methods)) {
    if (name == "sift") {
      methods.push_back(PredictWithSift(pairs, options.crop_fov_deg));
    } else if (name == "densecorrvol") {
      methods.push_back(
          PredictWithDenseCorrVol(ResolveWeightsPath(options.densecorrvol_weights, "densecorrvol_compact.pt"), pairs));
    } else if (name == "identity") {
      methods.push_back(PredictIdentity(pairs));
    } else if (IsReferenceMethod(name)) {
      methods.push_back(PredictReference(name, pairs));
    } else {
      throw std::invalid_argument("unknown comparison method '" + name + "' (available: " + kComparisonMethodNames +
                                  ")");
    }
  }
  return methods;
}

// Before any work: the calibrated copy goes to a new path, never over the weights or their sidecar, and
// is fitted on enough pairs of one network (each network of a routed pair has its own calibration).
void RequireCalibrationTarget(const std::string& weights_path, const std::string& target, size_t num_pairs) {
  if (ReadWeightsSidecar(SidecarPath(weights_path)).overlap_specialist) {
    throw std::invalid_argument("--calibrate: " + SidecarPath(weights_path) +
                                " names an overlap specialist; calibrate each network's weights on their own "
                                "(scripts/ship_weights.sh)");
  }
  const auto same = [](const std::string& a, const std::string& b) {
    return fs::weakly_canonical(fs::absolute(a)) == fs::weakly_canonical(fs::absolute(b));
  };
  if (same(target, weights_path) || same(target, SidecarPath(weights_path)) ||
      same(SidecarPath(target), SidecarPath(weights_path))) {
    throw std::invalid_argument("--calibrated_weights_path " + target + " is the input weights " + weights_path +
                                " (or their sidecar): the calibrated copy must go to a new path");
  }
  if (num_pairs < kMinCalibrationPairs) {
    throw std::invalid_argument("--calibrate needs at least " + std::to_string(kMinCalibrationPairs) +
                                " validation pairs, the manifest gives " + std::to_string(num_pairs));
  }
}

// The weights file copied (through a temporary) and the sidecar with the calibration beside it.
void WriteCalibratedWeights(const std::string& weights_path, const std::string& target, const nlohmann::json& sidecar) {
  WriteThroughTemporary(target, [&](const std::string& temporary) { fs::copy_file(weights_path, temporary); });
  WriteRotationSidecar(target, sidecar);
}

// The reliability of the network's sigma, after fitting the calibration when asked to. Without fitting, of
// each estimate's own sigma: with an overlap specialist, its pairs carry its calibration.
std::string SigmaCalibrationMarkdown(MethodPredictions& network, const std::string& weights_path,
                                     const std::string& manifest_path, const MethodComparisonOptions& options) {
  std::vector<double> errors;
  for (const EvaluatedPair& pair : network.evaluated) errors.push_back(pair.error_deg);
  if (!options.calibrate) {
    return std::string("\nReliability of σ (") + (network.sigma_calibrated ? "calibrated" : "uncalibrated") +
           "):\n\n" + ReliabilityMarkdown(ReliabilityCurveOfSigmas(network.sigma_deg, errors));
  }
  SigmaCalibration calibration = FitSigmaCalibration(network.disagreement_deg, errors);
  calibration.mirror_ensemble = network.mirror_ensemble;
  network.sidecar["sigma_calibration"] = calibration.ToJson();
  network.sidecar["sigma_calibration"]["manifest_digest"] = FileDigest(manifest_path);
  network.sidecar["sigma_calibration"]["weights_digest"] = FileDigest(weights_path);
  return "\nσ calibration (fitted on these pairs, written with the weights to " + options.calibrated_weights_path +
         "): scale " + std::to_string(calibration.scale) + ", offset " + std::to_string(calibration.offset_deg) +
         "°\n\n" + ReliabilityMarkdown(ReliabilityCurve(calibration, network.disagreement_deg, errors));
}

}  // namespace

void MethodComparisonOptions::Check() const {
  CheckOptionNonNegative("max_pairs", max_pairs);
  PrecisionFromName(precision);
  if (!(crop_fov_deg > 0.0 && crop_fov_deg < 180.0)) ThrowInvalidOption("fov_deg", "in (0, 180)", crop_fov_deg);
  if (calibrate && !network) throw std::invalid_argument("--calibrate needs the network (--network 1)");
  if (calibrate && calibrated_weights_path.empty()) {
    throw std::invalid_argument("--calibrate needs --calibrated_weights_path (the calibrated copy of the weights)");
  }
  if (!calibrate && !calibrated_weights_path.empty()) {
    throw std::invalid_argument("--calibrated_weights_path is only written with --calibrate 1");
  }
  for (const std::string& name : SplitCommas(comparison_methods)) {
    if (!IsComparisonMethod(name)) {
      throw std::invalid_argument("--baselines: unknown comparison method '" + name +
                                  "' (available: " + kComparisonMethodNames + ")");
    }
  }
  CheckOptionFiniteNonNegative("manhattan_snap_max_sigmas", manhattan_snap_max_sigmas);
  if (manhattan_snap_max_sigmas > 0 && !network) {
    throw std::invalid_argument("--manhattan_snap_max_sigmas needs the network (--network 1)");
  }
  if (!network && comparison_methods.empty()) {
    throw std::invalid_argument("nothing to evaluate (--network 0 and no --baselines)");
  }
}

std::vector<MethodPredictions> PredictWithNetwork(const std::string& weights_path, const std::vector<PairRecord>& pairs,
                                                  Precision precision, double manhattan_snap_max_sigmas) {
  RotationEstimator estimator(weights_path, "", precision);
  if (manhattan_snap_max_sigmas > 0) estimator.EnableManhattanSnap(manhattan_snap_max_sigmas);
  std::vector<std::pair<std::string, std::string>> keys;
  for (const PairRecord& pair : pairs) {
    estimator.AddImage(pair.image1_path, ReadColorImage(pair.image1_path));
    estimator.AddImage(pair.image2_path, ReadColorImage(pair.image2_path));
    keys.emplace_back(pair.image1_path, pair.image2_path);
  }
  const std::vector<RotationEstimate> estimates = estimator.EstimatePairs(keys);
  const std::vector<bool> rows_snapped =
      manhattan_snap_max_sigmas > 0 ? std::vector<bool>{false, true} : std::vector<bool>{false};
  std::vector<MethodPredictions> methods;
  for (const bool snapped : rows_snapped) {
    MethodPredictions method{"network " + estimator.weights_id(), {}, {}, {}, {}, estimator.sidecar(),
                             estimator.calibration().calibrated, estimator.mirror_ensemble()};
    if (snapped) method.name += " + Manhattan snap";
    for (size_t k = 0; k < pairs.size(); ++k) {
      AddPrediction(pairs[k], true, snapped ? estimates[k].cam2_from_cam1 : estimates[k].network_cam2_from_cam1,
                    &method, estimates[k].sigma_deg, estimates[k].swap_disagreement_deg);
    }
    methods.push_back(std::move(method));
  }
  return methods;
}

MethodPredictions PredictWithSift(const std::vector<PairRecord>& pairs, double crop_fov_deg) {
  MethodPredictions method{"SIFT+RANSAC", {}, {}, {}, {}, nullptr};
  for (const PairRecord& pair : pairs) {
    const cv::Mat image1 = ReadColorImage(pair.image1_path), image2 = ReadColorImage(pair.image2_path);
    const SiftRotationEstimate estimate =
        EstimateRotationWithSift(image1, image2, CropFocalLengthPx(image1.cols, crop_fov_deg));
    AddPrediction(pair, estimate.has_estimate, estimate.cam2_from_cam1, &method);
  }
  return method;
}

MethodPredictions PredictWithDenseCorrVol(const std::string& weights_path, const std::vector<PairRecord>& pairs) {
  LoadedDenseCorrVol loaded = LoadDenseCorrVolWeights(weights_path);
  DenseCorrVolTrainee network(loaded.network);
  const PairDataset data = PairDataset::FromPairs(pairs, loaded.network->config.backbone.image_size);
  const std::vector<QuaternionWxyz> predicted = QuaternionsOfRows(PredictPairs(network, data));
  MethodPredictions method{
      "DenseCorrVol " + loaded.sidecar.densecorrvol_config.preset + ":" + FileDigest(weights_path).substr(0, 8),
      {},
      {},
      {},
      {},
      nullptr};
  for (size_t k = 0; k < pairs.size(); ++k) AddPrediction(pairs[k], true, predicted[k], &method);
  return method;
}

bool IsReferenceMethod(const std::string& name) {
  return name == "true_pitch_zero_yaw" || name == "true_pitch_random_yaw" || name == "true_pitch_yaw_180";
}

bool IsComparisonMethod(const std::string& name) {
  return name == "sift" || name == "densecorrvol" || name == "identity" || IsReferenceMethod(name);
}

MethodPredictions PredictReference(const std::string& name, const std::vector<PairRecord>& pairs, uint64_t seed) {
  if (!IsReferenceMethod(name)) throw std::invalid_argument("not a reference method: '" + name + "'");
  MethodPredictions method{name, {}, {}, {}, {}, nullptr};
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> yaw(-180.0, 180.0);
  for (const PairRecord& pair : pairs) {
    double yaw_difference = yaw(random);
    if (name == "true_pitch_zero_yaw") yaw_difference = 0.0;
    if (name == "true_pitch_yaw_180") yaw_difference = 180.0;
    AddPrediction(pair, true,
                  CropPairRotation(CropView{0.0, pair.view1.pitch_deg}, CropView{yaw_difference, pair.view2.pitch_deg}),
                  &method);
  }
  return method;
}

MethodPredictions PredictIdentity(const std::vector<PairRecord>& pairs) {
  MethodPredictions method{"identity", {}, {}, {}, {}, nullptr};
  for (const PairRecord& pair : pairs) AddPrediction(pair, true, QuaternionWxyz(1, 0, 0, 0), &method);
  return method;
}

std::vector<PairRecord> EvenlySpacedPairs(const std::vector<PairRecord>& pairs, int max_pairs) {
  if (max_pairs <= 0 || static_cast<int>(pairs.size()) <= max_pairs) return pairs;
  std::vector<PairRecord> spread;
  for (int k = 0; k < max_pairs; ++k) spread.push_back(pairs[pairs.size() * k / max_pairs]);
  return spread;
}

std::string CompareRotationMethods(const std::string& manifest_path, const std::string& output_path,
                                   const MethodComparisonOptions& options) {
  torch::set_num_threads(EffectiveNumThreads(options.num_threads));
  RequireFolderOrAbsent(output_path);
  const std::vector<PairRecord> all_pairs = ReadPairManifest(manifest_path);
  if (all_pairs.empty()) throw std::runtime_error(manifest_path + ": no pairs");
  const std::vector<PairRecord> pairs = EvenlySpacedPairs(all_pairs, options.max_pairs);
  const std::string network_weights = options.network ? ResolveWeightsPath(options.weights) : "";
  if (options.calibrate) RequireCalibrationTarget(network_weights, options.calibrated_weights_path, pairs.size());
  std::vector<MethodPredictions> methods = PredictWithEveryMethod(pairs, network_weights, options);
  std::vector<ErrorTableRow> rows;
  for (const MethodPredictions& m : methods) {
    const std::vector<ErrorTableRow> method_rows = SummarizeErrors(m.name, m.evaluated);
    rows.insert(rows.end(), method_rows.begin(), method_rows.end());
  }
  std::string markdown =
      "Pairs: " + manifest_path + " (" + std::to_string(pairs.size()) + ")\n\n" + ErrorTableMarkdown(rows) +
      "\nThe median error split into relative yaw (the turn about camera 2's up) and tilt (what is left: pitch "
      "and roll):\n\n" +
      YawTiltTableMarkdown(rows);
  if (options.network) markdown += SigmaCalibrationMarkdown(methods[0], network_weights, manifest_path, options);
  fs::create_directories(output_path);
  WriteFileAtomically((fs::path(output_path) / "table.md").string(), markdown);
  WriteFileAtomically((fs::path(output_path) / "table.csv").string(), ErrorTableCsv(rows));
  WriteFileAtomically((fs::path(output_path) / "predictions.csv").string(), PredictionsCsv(pairs, methods));
  if (options.calibrate) WriteCalibratedWeights(network_weights, options.calibrated_weights_path, methods[0].sidecar);
  return markdown;
}

}  // namespace colmapx
