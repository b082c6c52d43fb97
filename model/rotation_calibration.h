// Calibrating the rotation network's uncertainty. The network has none of its own (nor does the paper);
// the disagreement d between f(I1, I2) and f(I2, I1)^-1 (of all four members with the mirror ensemble:
// rotation_estimator.h) is a per-pair signal, mapped to a per-axis
// standard deviation sigma = scale * (d + offset_deg). `scale` and `offset_deg` are fitted on validation
// pairs so that, as for an isotropic 3-D Gaussian rotation error, the median of error / sigma is the
// Maxwell median 1.5382 in each disagreement quartile on average (the reliability curve shows how well).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace colmapx {

// Median of the angle of a rotation whose axis-angle vector is N(0, sigma^2 I_3), in units of sigma.
constexpr double kMaxwellMedian = 1.5382;

struct SigmaCalibration {
  double scale = 1.0;
  double offset_deg = 5.0;  // uncalibrated defaults: generous
  bool calibrated = false;
  bool mirror_ensemble = false;  // fitted on the disagreement of the mirror ensemble (weights_sidecar.h)

  double SigmaDeg(double swap_disagreement_deg) const { return scale * (swap_disagreement_deg + offset_deg); }
  nlohmann::json ToJson() const;
  // The defaults when json is null; throws std::invalid_argument for a missing, mistyped or unusable value.
  static SigmaCalibration FromJson(const nlohmann::json& json);
};

struct ReliabilityBin {
  double mean_sigma_deg = 0.0;
  double predicted_median_error_deg = 0.0;  // kMaxwellMedian * sigma, averaged over the bin
  double observed_median_error_deg = 0.0;
  int count = 0;
};

// Fits the calibration on (disagreement, error) pairs of validation data. Needs at least 8 pairs.
SigmaCalibration FitSigmaCalibration(const std::vector<double>& disagreement_deg, const std::vector<double>& error_deg);

// Bins by predicted sigma (equal counts) for the reliability curve.
std::vector<ReliabilityBin> ReliabilityCurve(const SigmaCalibration& calibration,
                                             const std::vector<double>& disagreement_deg,
                                             const std::vector<double>& error_deg, int num_bins = 5);
// The same of sigmas as given (e.g. each estimate's own, where a routed estimator has two calibrations).
std::vector<ReliabilityBin> ReliabilityCurveOfSigmas(const std::vector<double>& sigma_deg,
                                                     const std::vector<double>& error_deg, int num_bins = 5);

std::string ReliabilityMarkdown(const std::vector<ReliabilityBin>& bins);

}  // namespace colmapx
