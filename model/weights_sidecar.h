// The JSON sidecar beside every weights file (WEIGHTS.json): format, preset, every config field, input
// normalization, the uncertainty calibration, the training data's manifest hash, command and step. Read and
// checked here, without LibTorch, so that a damaged sidecar is a named error before any network is built.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "model/dense_correlation_config.h"
#include "model/rotation_calibration.h"
#include "model/rotation_network_config.h"

namespace colmapx {

inline constexpr const char* kRotationNetworkSidecarFormat = "colmap-extended rotation network v1";
inline constexpr const char* kDenseCorrVolSidecarFormat = "colmap-extended densecorrvol v1";

std::string SidecarPath(const std::string& weights_path);

// A second network for the pairs this one finds overlapping: where this network's estimate turns by at most
// max_predicted_angle_deg, the specialist's estimate and its sigma are taken instead (rotation_estimator.h).
// An overlap specialist (trained on Large + Small pairs only) is more precise there and guesses on no-overlap
// pairs; the generalist's predicted angle keeps the no-overlap pairs away from it.
struct OverlapSpecialist {
  std::string weights;  // relative to the sidecar's folder
  double max_predicted_angle_deg = 0.0;
};

struct WeightsSidecar {
  nlohmann::json json;  // all of it, as read
  bool is_densecorrvol = false;
  RotationNetworkConfig network_config;    // when !is_densecorrvol
  DenseCorrVolConfig densecorrvol_config;  // when is_densecorrvol
  SigmaCalibration calibration;            // the defaults when the sidecar has none
  double fov_deg = kNetworkFovDeg;         // input.fov_deg, when the sidecar has it
  std::optional<OverlapSpecialist> overlap_specialist;
  // Each pair estimated on the crops and on both crops mirrored left-right too (rotation_estimator.h).
  bool mirror_ensemble = false;
};

// Parses and checks a sidecar's text: JSON object, one of the two formats, a config that passes Check(),
// the field of view in (0, 180), a usable sigma calibration, an overlap specialist (when named) with a
// weights path and an angle in (0, 180], mirror_ensemble (when present) a boolean. A sigma calibration
// fitted under the other mirror_ensemble setting does not fit these estimates' disagreement: it is read as
// the uncalibrated defaults. Throws std::runtime_error starting with `source`.
WeightsSidecar ParseWeightsSidecar(const std::string& text, const std::string& source);

// The specialist's weights file: its name taken relative to the folder of `weights_path`, whose sidecar names it.
std::string OverlapSpecialistPath(const std::string& weights_path, const OverlapSpecialist& specialist);

// ParseWeightsSidecar of the file; throws std::runtime_error naming it when it is missing or unreadable.
WeightsSidecar ReadWeightsSidecar(const std::string& sidecar_path);

// The field of view of the network's input crops (input.fov_deg; kNetworkFovDeg when the sidecar predates
// the field), degrees. Throws std::runtime_error for a value outside (0, 180).
double NetworkFovDeg(const nlohmann::json& sidecar);

// Rewrites only the sidecar (e.g. after calibrating the uncertainty), atomically.
void WriteRotationSidecar(const std::string& weights_path, const nlohmann::json& sidecar);

}  // namespace colmapx
