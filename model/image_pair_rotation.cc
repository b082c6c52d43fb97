#include "model/image_pair_rotation.h"

#include <torch/torch.h>

#include "common/atomic_file.h"
#include "common/file_checks.h"
#include "common/option_checks.h"
#include "common/rotation_conventions.h"
#include "common/threads.h"
#include "model/image_io.h"
#include "model/network_input.h"
#include "model/rotation_estimator.h"
#include "model/shipped_weights.h"

namespace colmapx {

void ImagePairRotationOptions::Check() const {
  CheckOptionNonNegative("focal_length1", focal_length1);
  CheckOptionNonNegative("focal_length2", focal_length2);
  CheckOptionFiniteNonNegative("manhattan_snap_max_sigmas", manhattan_snap_max_sigmas);
}

nlohmann::json EstimateImagePairRotation(const std::string& image_path1, const std::string& image_path2,
                                         const std::string& output_path, const ImagePairRotationOptions& options) {
  if (!output_path.empty()) RequireOutputApartFromInputs(output_path, {image_path1, image_path2, options.weights});
  torch::set_num_threads(EffectiveNumThreads(options.num_threads));
  RotationEstimator estimator(ResolveWeightsPath(options.weights));
  if (options.manhattan_snap_max_sigmas > 0) estimator.EnableManhattanSnap(options.manhattan_snap_max_sigmas);
  const int size = estimator.image_size();
  const double fov_deg = estimator.fov_deg();
  estimator.AddImage("1", NetworkCropOfImage(ReadColorImage(image_path1), size, fov_deg, options.focal_length1));
  estimator.AddImage("2", NetworkCropOfImage(ReadColorImage(image_path2), size, fov_deg, options.focal_length2));
  const RotationEstimate estimate = estimator.EstimatePairs({{"1", "2"}}).front();
  const Eigen::Matrix3d R = RotationMatrixFromQuaternion(estimate.cam2_from_cam1);
  const Eigen::Vector3d ypr = YawPitchRollDegFromRelativeRotation(R);
  const QuaternionWxyz& q = estimate.cam2_from_cam1;
  nlohmann::json result = {
      {"image1", image_path1},
      {"image2", image_path2},
      {"convention", "cam2_from_cam1: x_cam2 = R x_cam1, COLMAP camera axes (x right, y down, z forward)"},
      {"quaternion_wxyz", {q(0), q(1), q(2), q(3)}},
      {"matrix", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
      {"yaw_pitch_roll_deg", {ypr(0), ypr(1), ypr(2)}},
      {"angle_deg", RotationAngleDeg(R)},
      {"sigma_deg", estimate.sigma_deg},
      {"swap_disagreement_deg", estimate.swap_disagreement_deg},
      {"sigma_calibrated", estimator.calibration().calibrated},
      {"weights", estimator.weights_id()}};
  if (options.manhattan_snap_max_sigmas > 0) {
    const QuaternionWxyz& network = estimate.network_cam2_from_cam1;
    result["manhattan_snap"] = {{"max_sigmas", options.manhattan_snap_max_sigmas},
                                {"snapped", estimate.snapped_to_manhattan_frames},
                                {"network_quaternion_wxyz", {network(0), network(1), network(2), network(3)}}};
  }
  if (!output_path.empty()) WriteFileAtomically(output_path, result.dump(2) + "\n");
  return result;
}

}  // namespace colmapx
