#include "model/rotation_evaluation.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "common/statistics.h"

namespace colmapx {
namespace {

ErrorTableRow Summarize(const std::string& method, const std::string& overlap,
                        const std::vector<EvaluatedPair>& pairs) {
  ErrorTableRow row;
  row.method = method;
  row.overlap = overlap;
  row.num_pairs = static_cast<int>(pairs.size());
  std::vector<double> errors, yaw_errors, tilt_errors;
  for (const EvaluatedPair& p : pairs) {
    if (!p.has_estimate) continue;
    errors.push_back(p.error_deg);
    yaw_errors.push_back(p.yaw_tilt.yaw_deg);
    tilt_errors.push_back(p.yaw_tilt.tilt_deg);
  }
  row.num_estimated = static_cast<int>(errors.size());
  if (errors.empty()) return row;
  const size_t n = errors.size();
  row.median_deg = Median(errors);
  row.median_yaw_error_deg = Median(yaw_errors);
  row.median_tilt_error_deg = Median(tilt_errors);
  double sum = 0.0;
  int within10 = 0, within30 = 0;
  for (const double e : errors) {
    sum += e;
    within10 += e <= 10.0;
    within30 += e <= 30.0;
  }
  row.mean_deg = sum / n;
  row.percent_within_10_deg = 100.0 * within10 / n;
  row.percent_within_30_deg = 100.0 * within30 / n;
  return row;
}

}  // namespace

std::vector<ErrorTableRow> SummarizeErrors(const std::string& method, const std::vector<EvaluatedPair>& pairs) {
  std::vector<ErrorTableRow> rows;
  for (const OverlapClass c : {OverlapClass::kLarge, OverlapClass::kSmall, OverlapClass::kNone}) {
    std::vector<EvaluatedPair> of_class;
    std::copy_if(pairs.begin(), pairs.end(), std::back_inserter(of_class),
                 [c](const EvaluatedPair& p) { return p.overlap == c; });
    if (!of_class.empty()) rows.push_back(Summarize(method, OverlapClassName(c), of_class));
  }
  rows.push_back(Summarize(method, "all", pairs));
  return rows;
}

std::string ErrorTableMarkdown(const std::vector<ErrorTableRow>& rows) {
  std::ostringstream out;
  out << "| method | overlap | pairs | estimated | Avg° | Med° | % ≤ 10° | % ≤ 30° |\n"
      << "|---|---|---:|---:|---:|---:|---:|---:|\n"
      << std::fixed << std::setprecision(2);
  for (const ErrorTableRow& r : rows) {
    out << "| " << r.method << " | " << r.overlap << " | " << r.num_pairs << " | " << std::setprecision(1)
        << 100.0 * r.num_estimated / std::max(1, r.num_pairs) << "% | " << std::setprecision(2) << r.mean_deg << " | "
        << r.median_deg << " | " << std::setprecision(1) << r.percent_within_10_deg << " | " << r.percent_within_30_deg
        << " |\n";
  }
  return out.str();
}

std::string YawTiltTableMarkdown(const std::vector<ErrorTableRow>& rows) {
  std::ostringstream out;
  out << "| method | overlap | Med° | Med yaw° (about camera 2's up) | Med tilt° (pitch and roll) |\n"
      << "|---|---|---:|---:|---:|\n"
      << std::fixed << std::setprecision(2);
  for (const ErrorTableRow& r : rows) {
    if (r.num_estimated == 0) continue;
    out << "| " << r.method << " | " << r.overlap << " | " << r.median_deg << " | " << r.median_yaw_error_deg << " | "
        << r.median_tilt_error_deg << " |\n";
  }
  return out.str();
}

std::string ErrorTableCsv(const std::vector<ErrorTableRow>& rows) {
  std::ostringstream out;
  out << "method,overlap,pairs,estimated,mean_deg,median_deg,percent_within_10_deg,percent_within_30_deg,"
         "median_yaw_error_deg,median_tilt_error_deg\n"
      << std::setprecision(8);
  for (const ErrorTableRow& r : rows) {
    out << r.method << "," << r.overlap << "," << r.num_pairs << "," << r.num_estimated << "," << r.mean_deg << ","
        << r.median_deg << "," << r.percent_within_10_deg << "," << r.percent_within_30_deg << ","
        << r.median_yaw_error_deg << "," << r.median_tilt_error_deg << "\n";
  }
  return out.str();
}

}  // namespace colmapx
