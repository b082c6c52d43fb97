// The seed paper's Table 1: Avg, Med and % <= 10 deg of the geodesic error per overlap class and overall,
// and % <= 30 deg (a progress signal where few pairs are within 10 deg yet).
// A method without an estimate for some pairs (SIFT) is summarized over the pairs it estimated, with the
// share of pairs estimated beside it, as the paper reports it.
#pragma once

#include <string>
#include <vector>

#include "common/rotation_conventions.h"

namespace colmapx {

struct EvaluatedPair {
  OverlapClass overlap = OverlapClass::kLarge;
  bool has_estimate = true;
  double error_deg = 0.0;
  YawTiltErrorDeg yaw_tilt;  // the error about camera 2's up and off it (SplitErrorAboutUp)
};

struct ErrorTableRow {
  std::string method;
  std::string overlap;  // Large, Small, None or all
  int num_pairs = 0;
  int num_estimated = 0;
  double mean_deg = 0.0, median_deg = 0.0;  // over the estimated pairs
  double percent_within_10_deg = 0.0, percent_within_30_deg = 0.0;
  double median_yaw_error_deg = 0.0, median_tilt_error_deg = 0.0;
};

// Rows Large, Small, None, all (classes without pairs are left out; "all" always present).
std::vector<ErrorTableRow> SummarizeErrors(const std::string& method, const std::vector<EvaluatedPair>& pairs);
std::string ErrorTableMarkdown(const std::vector<ErrorTableRow>& rows);
// Each row's median error split into relative yaw (about camera 2's up) and tilt: which part a method
// gets wrong (a network that learned only the horizons has tilt near 0 and yaw near the whole error).
std::string YawTiltTableMarkdown(const std::vector<ErrorTableRow>& rows);
std::string ErrorTableCsv(const std::vector<ErrorTableRow>& rows);

}  // namespace colmapx
