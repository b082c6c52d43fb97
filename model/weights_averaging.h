// Weighted averages of trained weights files of one network ("model soups"): stages of one campaign lie
// in one basin, and their average can keep what each stage learned better than either end point.
#pragma once

#include <string>
#include <vector>

namespace colmapx {

struct WeightsFileShare {
  std::string path;  // a rotation network or DenseCorrVol weights file (with its sidecar)
  double fraction;   // its share of the average
};

// Writes to `output_path` (atomically, with a sidecar) the network whose every parameter and floating-point
// buffer is the fraction-weighted sum of the inputs' (integer buffers, BatchNorm's batch counters, are the
// first input's). The sidecar is the last input's, with the list of inputs added as "averaged_from" and no
// sigma calibration (calibrate the average on validation pairs before use). Throws std::invalid_argument
// for fewer than two inputs, a fraction outside [0, 1], fractions that do not sum to 1, or an output that is
// an input; std::runtime_error naming the file for an input that does not load, of the other network, or of
// another configuration than the first.
void AverageWeightsFiles(const std::vector<WeightsFileShare>& inputs, const std::string& output_path);

}  // namespace colmapx
