// The sigma calibration recovers a known error model.
#include <random>

#include <gtest/gtest.h>

#include "model/rotation_calibration.h"
#include "tests/support/synthetic_crops.h"

namespace colmapx {
namespace {

TEST(RotationCalibration, FittedSigmaMatchesObservedErrorsOfAKnownModel) {
  // Errors whose per-axis sigma is 0.5 * (d + 2): the fit must recover a flat reliability curve.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  std::vector<double> d, e;
  for (int k = 0; k < 4000; ++k) {
    const double disagreement = 20.0 * k / 4000.0, sigma = 0.5 * (disagreement + 2.0);
    d.push_back(disagreement);
    e.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).norm() * sigma);
  }
  const SigmaCalibration calibration = FitSigmaCalibration(d, e);
  for (const ReliabilityBin& bin : ReliabilityCurve(calibration, d, e)) {
    EXPECT_NEAR(bin.observed_median_error_deg / bin.predicted_median_error_deg, 1.0, 0.15);
  }
  EXPECT_NEAR(calibration.SigmaDeg(10.0), 6.0, 1.0);
}

// The reliability curve of sigmas as given (a routed estimator's pairs carry two calibrations) bins by the
// sigma itself: two networks' pairs, each with its own scale, are judged each by its own sigma.
TEST(RotationCalibration, ReliabilityOfGivenSigmasJudgesEachPairByItsOwnSigma) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  std::vector<double> sigma, e, d;
  const SigmaCalibration wide{2.0, 1.0, true, false}, narrow{0.5, 1.0, true, false};
  for (int k = 0; k < 4000; ++k) {
    const double disagreement = 10.0 * (k / 2) / 2000.0;
    const SigmaCalibration& calibration = k % 2 ? wide : narrow;
    sigma.push_back(calibration.SigmaDeg(disagreement));
    d.push_back(disagreement);
    e.push_back(Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).norm() * sigma.back());
  }
  for (const ReliabilityBin& bin : ReliabilityCurveOfSigmas(sigma, e)) {
    EXPECT_NEAR(bin.observed_median_error_deg / bin.predicted_median_error_deg, 1.0, 0.15);
  }
  // One calibration for both networks' pairs misjudges them.
  const std::vector<ReliabilityBin> one = ReliabilityCurve(narrow, d, e);
  EXPECT_GT(one.back().observed_median_error_deg / one.back().predicted_median_error_deg, 1.5);
}

}  // namespace
}  // namespace colmapx
