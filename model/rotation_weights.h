// Weights files of the rotation network and of the DenseCorrVol baseline: WEIGHTS (torch::save of the
// module) + WEIGHTS.json (sidecar: format, preset, every config field, input normalization, the uncertainty
// calibration, the training data's manifest hash, the training command and step).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "common/file_digest.h"

#include "model/dense_correlation_network.h"
#include "model/rotation_network.h"
#include "model/weights_sidecar.h"

namespace colmapx {

struct LoadedRotationNetwork {
  RotationNetwork network{nullptr};
  WeightsSidecar sidecar;  // checked: config, calibration, field of view, and the JSON as read
};

// Writes both files atomically (temporary names, then renames; the sidecar last). `sidecar` gets the config,
// format and normalization added. Throws std::runtime_error naming the path.
void SaveRotationWeights(RotationNetwork& network, const std::string& weights_path, nlohmann::json sidecar);

// Throws std::runtime_error naming the file: missing weights, a sidecar that ReadWeightsSidecar refuses or
// of the other network, a preset other than `expected_preset` (when not empty), or weights that do not load
// into the sidecar's network (truncated, or another configuration). The network is returned in eval mode.
LoadedRotationNetwork LoadRotationWeights(const std::string& weights_path, const std::string& expected_preset = "");

struct LoadedDenseCorrVol {
  DenseCorrVolNetwork network{nullptr};
  WeightsSidecar sidecar;
};

// As SaveRotationWeights / LoadRotationWeights, with a sidecar format of its own: a DenseCorrVol file is
// refused where rotation network weights are expected and the other way round.
void SaveDenseCorrVolWeights(DenseCorrVolNetwork& network, const std::string& weights_path, nlohmann::json sidecar);
LoadedDenseCorrVol LoadDenseCorrVolWeights(const std::string& weights_path);

}  // namespace colmapx
