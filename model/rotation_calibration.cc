#include "model/rotation_calibration.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "common/statistics.h"

namespace colmapx {
namespace {

// Median of error / (d + offset) over all pairs.
double MedianRatio(const std::vector<double>& d, const std::vector<double>& e, double offset) {
  std::vector<double> ratios;
  for (size_t k = 0; k < d.size(); ++k) ratios.push_back(e[k] / (d[k] + offset));
  return Median(ratios);
}

}  // namespace

nlohmann::json SigmaCalibration::ToJson() const {
  return {{"model", "sigma_deg = scale * (swap_disagreement_deg + offset_deg)"},
          {"scale", scale},
          {"offset_deg", offset_deg},
          {"calibrated", calibrated},
          {"mirror_ensemble", mirror_ensemble}};
}

SigmaCalibration SigmaCalibration::FromJson(const nlohmann::json& json) {
  SigmaCalibration calibration;
  if (json.is_null()) return calibration;
  try {
    calibration.scale = json.at("scale").get<double>();
    calibration.offset_deg = json.at("offset_deg").get<double>();
    calibration.calibrated = json.value("calibrated", false);
    calibration.mirror_ensemble = json.value("mirror_ensemble", false);
  } catch (const nlohmann::json::exception& error) {
    throw std::invalid_argument(std::string("sigma_calibration: ") + error.what());
  }
  // sigma = scale * (disagreement + offset) must be a positive, finite number of degrees for every pair.
  if (!(std::isfinite(calibration.scale) && calibration.scale > 0.0 && calibration.scale < 1e6))
    throw std::invalid_argument("sigma_calibration: scale must be in (0, 1e6), not " + json.at("scale").dump());
  if (!(std::isfinite(calibration.offset_deg) && calibration.offset_deg > 0.0 && calibration.offset_deg <= 360.0))
    throw std::invalid_argument("sigma_calibration: offset_deg must be in (0, 360], not " +
                                json.at("offset_deg").dump());
  return calibration;
}

SigmaCalibration FitSigmaCalibration(const std::vector<double>& disagreement_deg,
                                     const std::vector<double>& error_deg) {
  if (disagreement_deg.size() != error_deg.size() || disagreement_deg.size() < 8) {
    throw std::invalid_argument("sigma calibration needs at least 8 validation pairs");
  }
  // For each offset on a grid, the scale that makes the overall median right; keep the offset whose
  // reliability curve is flattest (least squared log-ratio of observed to predicted median per bin).
  SigmaCalibration best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double offset = 0.25; offset <= 64.0; offset *= 1.25) {
    SigmaCalibration candidate;
    candidate.offset_deg = offset;
    candidate.scale = MedianRatio(disagreement_deg, error_deg, offset) / kMaxwellMedian;
    candidate.calibrated = true;
    if (!(candidate.scale > 0.0)) continue;
    double cost = 0.0;
    for (const ReliabilityBin& bin : ReliabilityCurve(candidate, disagreement_deg, error_deg, 4)) {
      cost += std::pow(std::log((bin.observed_median_error_deg + 0.1) / (bin.predicted_median_error_deg + 0.1)), 2);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = candidate;
    }
  }
  return best;
}

std::vector<ReliabilityBin> ReliabilityCurve(const SigmaCalibration& calibration,
                                             const std::vector<double>& disagreement_deg,
                                             const std::vector<double>& error_deg, int num_bins) {
  std::vector<double> sigma_deg;
  for (const double d : disagreement_deg) sigma_deg.push_back(calibration.SigmaDeg(d));
  return ReliabilityCurveOfSigmas(sigma_deg, error_deg, num_bins);
}

std::vector<ReliabilityBin> ReliabilityCurveOfSigmas(const std::vector<double>& sigma_deg,
                                                     const std::vector<double>& error_deg, int num_bins) {
  std::vector<size_t> order(sigma_deg.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return sigma_deg[a] < sigma_deg[b]; });
  std::vector<ReliabilityBin> bins;
  for (int b = 0; b < num_bins; ++b) {
    const size_t begin = order.size() * b / num_bins, end = order.size() * (b + 1) / num_bins;
    if (begin == end) continue;
    ReliabilityBin bin;
    std::vector<double> errors;
    for (size_t k = begin; k < end; ++k) {
      bin.mean_sigma_deg += sigma_deg[order[k]];
      errors.push_back(error_deg[order[k]]);
    }
    bin.count = static_cast<int>(end - begin);
    bin.mean_sigma_deg /= bin.count;
    bin.predicted_median_error_deg = kMaxwellMedian * bin.mean_sigma_deg;
    bin.observed_median_error_deg = Median(errors);
    bins.push_back(bin);
  }
  return bins;
}

std::string ReliabilityMarkdown(const std::vector<ReliabilityBin>& bins) {
  std::ostringstream out;
  out << "| pairs | mean σ° | predicted median error° | observed median error° |\n|---:|---:|---:|---:|\n"
      << std::fixed << std::setprecision(2);
  for (const ReliabilityBin& bin : bins) {
    out << "| " << bin.count << " | " << bin.mean_sigma_deg << " | " << bin.predicted_median_error_deg << " | "
        << bin.observed_median_error_deg << " |\n";
  }
  return out.str();
}

}  // namespace colmapx
