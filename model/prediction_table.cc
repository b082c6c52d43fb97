#include "model/prediction_table.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "common/comma_list.h"

namespace colmapx {

std::vector<PairPrediction> ReadPredictionTable(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw std::runtime_error(path + ": cannot read the predictions");
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line_number) + ": " + what);
  };
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) fail("no column '" + name + "' (a predictions.csv of rotation_model_evaluator)");
    return static_cast<size_t>(it - header.begin());
  };
  std::vector<size_t> at;
  std::vector<PairPrediction> predictions;
  while (std::getline(stream, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitCommas(line);
    if (header.empty()) {
      header = f;
      for (const char* name : {"method", "pair_id", "has_estimate", "qw", "qx", "qy", "qz", "sigma_deg"}) {
        at.push_back(column(name));
      }
      continue;
    }
    if (f.size() != header.size()) fail("expected " + std::to_string(header.size()) + " columns");
    PairPrediction prediction;
    prediction.method = f[at[0]];
    prediction.pair_id = f[at[1]];
    try {
      prediction.has_estimate = std::stoi(f[at[2]]) != 0;
      prediction.cam2_from_cam1 =
          QuaternionWxyz(std::stod(f[at[3]]), std::stod(f[at[4]]), std::stod(f[at[5]]), std::stod(f[at[6]]));
      prediction.sigma_deg = std::stod(f[at[7]]);
    } catch (const std::exception& error) {
      fail(std::string("malformed value: ") + error.what());
    }
    if (prediction.has_estimate && std::abs(prediction.cam2_from_cam1.norm() - 1.0) > 1e-4) {
      fail("the quaternion is not a unit quaternion");
    }
    predictions.push_back(prediction);
  }
  if (header.empty()) throw std::runtime_error(path + ": empty (no header)");
  return predictions;
}

}  // namespace colmapx
