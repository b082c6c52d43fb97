// rotation_model_evaluator: a pair manifest + weights (and/or baselines) -> the seed paper's Table 1 as
// Markdown and CSV, and every pair's prediction. Baselines: sift (OpenCV SIFT + RANSAC), densecorrvol (Cai
// et al.'s network, --densecorrvol_weights, default the shipped model/weights/densecorrvol_compact.pt) and
// identity. --calibrate 1 fits the uncertainty calibration on this
// manifest (use validation pairs) and records it in the weights' sidecar, with the reliability curve.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "model/image_io.h"
#include "model/pair_manifest.h"
#include "model/panorama_crops.h"
#include "model/rotation_estimator.h"
#include "model/rotation_evaluation.h"
#include "model/rotation_training.h"
#include "model/rotation_weights.h"
#include "model/sift_rotation_baseline.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/default_weights.h"
#include "util/option_manager.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct MethodResult {
  std::string name;
  std::vector<EvaluatedPair> evaluated;
  std::vector<QuaternionWxyz> predictions;
  std::vector<double> sigma_deg, disagreement_deg;
  nlohmann::json sidecar;  // the network's weights sidecar (null for baselines)
};

MethodResult EvaluateNetwork(const std::string& weights, const std::vector<PairRecord>& pairs) {
  RotationEstimator estimator(weights);
  std::vector<std::pair<std::string, std::string>> keys;
  for (const PairRecord& pair : pairs) {
    estimator.AddImage(pair.image1_path, ReadColorImage(pair.image1_path));
    estimator.AddImage(pair.image2_path, ReadColorImage(pair.image2_path));
    keys.emplace_back(pair.image1_path, pair.image2_path);
  }
  MethodResult result{"network " + estimator.weights_id(), {}, {}, {}, {}, estimator.sidecar()};
  const std::vector<RotationEstimate> estimates = estimator.EstimatePairs(keys);
  for (size_t k = 0; k < pairs.size(); ++k) {
    result.predictions.push_back(estimates[k].cam2_from_cam1);
    result.sigma_deg.push_back(estimates[k].sigma_deg);
    result.disagreement_deg.push_back(estimates[k].swap_disagreement_deg);
    result.evaluated.push_back({pairs[k].overlap, true, GeodesicErrorDeg(estimates[k].cam2_from_cam1, pairs[k].cam2_from_cam1)});
  }
  return result;
}

MethodResult EvaluateSift(const std::vector<PairRecord>& pairs, double fov_deg) {
  MethodResult result{"SIFT+RANSAC", {}, {}, {}, {}, nullptr};
  for (const PairRecord& pair : pairs) {
    const cv::Mat image1 = ReadColorImage(pair.image1_path), image2 = ReadColorImage(pair.image2_path);
    const SiftRotationEstimate estimate =
        EstimateRotationWithSift(image1, image2, CropFocalLengthPx(image1.cols, fov_deg));
    result.predictions.push_back(estimate.cam2_from_cam1);
    result.sigma_deg.push_back(std::nan(""));
    result.disagreement_deg.push_back(std::nan(""));
    result.evaluated.push_back({pair.overlap, estimate.has_estimate,
                                estimate.has_estimate ? GeodesicErrorDeg(estimate.cam2_from_cam1, pair.cam2_from_cam1)
                                                      : std::nan("")});
  }
  return result;
}

MethodResult EvaluateDenseCorrVol(const std::string& weights, const std::vector<PairRecord>& pairs) {
  LoadedDenseCorrVol loaded = LoadDenseCorrVolWeights(weights);
  DenseCorrVolTrainee model(loaded.network);
  const PairDataset data = PairDataset::FromPairs(pairs, loaded.network->config.backbone.image_size);
  const torch::Tensor predicted = PredictPairs(model, data).to(torch::kDouble);
  MethodResult result{"DenseCorrVol " + loaded.sidecar.value("preset", "") + ":" + FileDigest(weights).substr(0, 8),
                      {}, {}, {}, {}, nullptr};
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto q = predicted[static_cast<int64_t>(k)];
    const QuaternionWxyz prediction(q[0].item<double>(), q[1].item<double>(), q[2].item<double>(), q[3].item<double>());
    result.predictions.push_back(prediction);
    result.sigma_deg.push_back(std::nan(""));
    result.disagreement_deg.push_back(std::nan(""));
    result.evaluated.push_back({pairs[k].overlap, true, GeodesicErrorDeg(prediction, pairs[k].cam2_from_cam1)});
  }
  return result;
}

// The rotation a method that learned nothing would predict: the identity. Its error is the pair's angle.
MethodResult EvaluateIdentity(const std::vector<PairRecord>& pairs) {
  MethodResult result{"identity", {}, {}, {}, {}, nullptr};
  for (const PairRecord& pair : pairs) {
    result.predictions.push_back(QuaternionWxyz(1, 0, 0, 0));
    result.sigma_deg.push_back(std::nan(""));
    result.disagreement_deg.push_back(std::nan(""));
    result.evaluated.push_back({pair.overlap, true, GeodesicErrorDeg(QuaternionWxyz(1, 0, 0, 0), pair.cam2_from_cam1)});
  }
  return result;
}

std::string PredictionsCsv(const std::vector<PairRecord>& pairs, const std::vector<MethodResult>& methods) {
  std::ostringstream out;
  out << "method,pair_id,overlap,has_estimate,qw,qx,qy,qz,error_deg,sigma_deg,swap_disagreement_deg\n"
      << std::setprecision(8);
  for (const MethodResult& m : methods) {
    for (size_t k = 0; k < pairs.size(); ++k) {
      const QuaternionWxyz& q = m.predictions[k];
      out << m.name << "," << pairs[k].pair_id << "," << OverlapClassName(pairs[k].overlap) << ","
          << m.evaluated[k].has_estimate << "," << q(0) << "," << q(1) << "," << q(2) << "," << q(3) << ","
          << m.evaluated[k].error_deg << "," << m.sigma_deg[k] << "," << m.disagreement_deg[k] << "\n";
    }
  }
  return out.str();
}

}  // namespace

int RunRotationModelEvaluator(int argc, char** argv) {
  std::string manifest, weights, densecorrvol_weights, baselines, output_path;
  int max_pairs = 0, num_threads = 2;
  double fov_deg = 90.0;
  bool network = true, calibrate = false;
  colmap::OptionManager options;
  options.AddRequiredOption("manifest", &manifest, "pairs.csv of panorama_pair_generator");
  options.AddDefaultOption("weights", &weights, "default: the shipped weights");
  options.AddDefaultOption("network", &network, "0: baselines only");
  options.AddDefaultOption("baselines", &baselines, "comma-separated: sift, densecorrvol, identity");
  options.AddDefaultOption("densecorrvol_weights", &densecorrvol_weights, "default: the shipped DenseCorrVol weights");
  options.AddRequiredOption("output_path", &output_path, "folder for table.md, table.csv, predictions.csv");
  options.AddDefaultOption("max_pairs", &max_pairs, "0: all");
  options.AddDefaultOption("fov_deg", &fov_deg);
  options.AddDefaultOption("calibrate", &calibrate, "fit the sigma calibration on these pairs, store it in the sidecar");
  options.AddDefaultOption("num_threads", &num_threads);
  options.Parse(argc, argv);

  try {
    torch::set_num_threads(num_threads);
    if (fs::exists(output_path) && !fs::is_directory(output_path)) throw std::runtime_error(output_path + ": not a folder");
    std::vector<PairRecord> pairs = ReadPairManifest(manifest);
    if (pairs.empty()) throw std::runtime_error(manifest + ": no pairs");
    if (max_pairs > 0 && static_cast<int>(pairs.size()) > max_pairs) {
      std::vector<PairRecord> spread;  // evenly spaced: the manifest is sorted by class
      for (int k = 0; k < max_pairs; ++k) spread.push_back(pairs[pairs.size() * k / max_pairs]);
      pairs = spread;
    }
    std::vector<MethodResult> methods;
    std::string weights_path;
    if (network) {
      weights_path = ResolveWeightsPath(weights);
      methods.push_back(EvaluateNetwork(weights_path, pairs));
    }
    std::stringstream names(baselines);
    for (std::string name; std::getline(names, name, ',');) {
      if (name == "sift") {
        methods.push_back(EvaluateSift(pairs, fov_deg));
      } else if (name == "densecorrvol") {
        methods.push_back(EvaluateDenseCorrVol(ResolveWeightsPath(densecorrvol_weights, "densecorrvol_compact.pt"), pairs));
      } else if (name == "identity") {
        methods.push_back(EvaluateIdentity(pairs));
      } else {
        throw std::invalid_argument("unknown baseline '" + name + "' (available: sift, densecorrvol, identity)");
      }
    }
    if (methods.empty()) throw std::invalid_argument("nothing to evaluate (--network 0 and no --baselines)");
    std::vector<ErrorTableRow> rows;
    for (const MethodResult& m : methods) {
      const std::vector<ErrorTableRow> method_rows = SummarizeErrors(m.name, m.evaluated);
      rows.insert(rows.end(), method_rows.begin(), method_rows.end());
    }
    std::string markdown = "Pairs: " + manifest + " (" + std::to_string(pairs.size()) + ")\n\n" + ErrorTableMarkdown(rows);
    if (calibrate && !network) throw std::invalid_argument("--calibrate needs the network");
    if (network) {
      MethodResult& net = methods[0];
      std::vector<double> errors;
      for (const EvaluatedPair& p : net.evaluated) errors.push_back(p.error_deg);
      const SigmaCalibration calibration =
          calibrate ? FitSigmaCalibration(net.disagreement_deg, errors)
                    : SigmaCalibration::FromJson(net.sidecar.value("sigma_calibration", nlohmann::json()));
      if (calibrate) {
        net.sidecar["sigma_calibration"] = calibration.ToJson();
        net.sidecar["sigma_calibration"]["manifest_digest"] = FileDigest(manifest);
        WriteRotationSidecar(weights_path, net.sidecar);
        markdown += "\nσ calibration (fitted on these pairs, written to " + SidecarPath(weights_path) + "): scale " +
                    std::to_string(calibration.scale) + ", offset " + std::to_string(calibration.offset_deg) + "°\n\n";
      } else {
        markdown += std::string("\nReliability of σ (") + (calibration.calibrated ? "calibrated" : "uncalibrated") +
                    "):\n\n";
      }
      markdown += ReliabilityMarkdown(ReliabilityCurve(calibration, net.disagreement_deg, errors));
    }
    fs::create_directories(output_path);
    WriteFileAtomically((fs::path(output_path) / "table.md").string(), markdown);
    WriteFileAtomically((fs::path(output_path) / "table.csv").string(), ErrorTableCsv(rows));
    WriteFileAtomically((fs::path(output_path) / "predictions.csv").string(), PredictionsCsv(pairs, methods));
    std::cout << markdown << std::endl;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_model_evaluator: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
