// Small statistics shared by the evaluator, the calibration and the trainer's validation.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace colmapx {

// The median (mean of the two middle values for an even count); NaN when empty.
inline double Median(std::vector<double> values) {
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace colmapx
