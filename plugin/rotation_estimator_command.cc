// rotation_estimator: two images -> their relative rotation (cam2_from_cam1, COLMAP camera axes) as
// quaternion, matrix and yaw/pitch/roll, with sigma, as JSON. Images of any size are centre-cropped (or
// padded) to the network's field of view using the focal length when given, else the central square is
// taken as the network's field of view.
#include <iostream>

#include <nlohmann/json.hpp>

#include "model/image_io.h"
#include "model/network_input.h"
#include "model/rotation_estimator.h"
#include "plugin/atomic_file.h"
#include "plugin/commands.h"
#include "plugin/default_weights.h"
#include "util/option_manager.h"

namespace colmapx {

int RunRotationEstimator(int argc, char** argv) {
  std::string image_path1, image_path2, weights, output_path;
  double focal_length1 = 0.0, focal_length2 = 0.0, fov_deg = 90.0;
  int num_threads = 2;
  colmap::OptionManager options;
  options.AddRequiredOption("image_path1", &image_path1);
  options.AddRequiredOption("image_path2", &image_path2);
  options.AddDefaultOption("weights", &weights, "default: the shipped weights");
  options.AddDefaultOption("focal_length1", &focal_length1, "pixels; 0: unknown");
  options.AddDefaultOption("focal_length2", &focal_length2, "pixels; 0: unknown");
  options.AddDefaultOption("fov_deg", &fov_deg, "the network's field of view");
  options.AddDefaultOption("output_path", &output_path, "JSON file; the JSON is printed either way");
  options.AddDefaultOption("num_threads", &num_threads);
  options.Parse(argc, argv);
  try {
    torch::set_num_threads(num_threads);
    const std::string weights_path = ResolveWeightsPath(weights);
    RotationEstimator estimator(weights_path);
    const int size = estimator.image_size();
    estimator.AddImage("1", NetworkCropOfImage(ReadColorImage(image_path1), size, fov_deg, focal_length1));
    estimator.AddImage("2", NetworkCropOfImage(ReadColorImage(image_path2), size, fov_deg, focal_length2));
    const RotationEstimate estimate = estimator.EstimatePairs({{"1", "2"}}).front();
    const Eigen::Matrix3d R = RotationMatrixFromQuaternion(estimate.cam2_from_cam1);
    const Eigen::Vector3d ypr = YawPitchRollDegFromRelativeRotation(R);
    nlohmann::json result = {
        {"image1", image_path1},
        {"image2", image_path2},
        {"convention", "cam2_from_cam1: x_cam2 = R x_cam1, COLMAP camera axes (x right, y down, z forward)"},
        {"quaternion_wxyz", {estimate.cam2_from_cam1(0), estimate.cam2_from_cam1(1), estimate.cam2_from_cam1(2),
                             estimate.cam2_from_cam1(3)}},
        {"matrix", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
        {"yaw_pitch_roll_deg", {ypr(0), ypr(1), ypr(2)}},
        {"angle_deg", RotationAngleDeg(R)},
        {"sigma_deg", estimate.sigma_deg},
        {"swap_disagreement_deg", estimate.swap_disagreement_deg},
        {"sigma_calibrated", estimator.sidecar().contains("sigma_calibration")},
        {"weights", estimator.weights_id()}};
    const std::string text = result.dump(2) + "\n";
    if (!output_path.empty()) WriteFileAtomically(output_path, text);
    std::cout << text;
  } catch (const std::exception& error) {
    std::cerr << "ERROR: rotation_estimator: " << error.what() << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}

}  // namespace colmapx
