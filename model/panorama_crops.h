// Perspective crops of equirectangular panoramas, the training and test data of the rotation network
// (Cai et al.'s protocol: 90 deg FoV, yaw and pitch, roll 0).
//
// Panorama frame = the camera frame of the crop at yaw = pitch = 0 (COLMAP axes: x right, y down,
// z forward; the panorama's centre column looks along +z). A crop's world->camera rotation is
// PanoramaCropCamFromWorld(yaw, pitch) of common/rotation_conventions.h. Pixel centres are at integer
// coordinates of the cv::Mat, i.e. COLMAP's (col + 0.5, row + 0.5).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace colmapx {

struct CropView {
  double yaw_deg = 0.0;    // > 0 turns right
  double pitch_deg = 0.0;  // > 0 looks up
};

// The crop's world->camera rotation, world = the panorama frame: PanoramaCropCamFromWorld of the view's
// angles.
Eigen::Matrix3d CropCamFromPanorama(const CropView& view);

// Focal length in pixels of a square crop of `size` pixels with horizontal field of view `fov_deg`.
double CropFocalLengthPx(int size, double fov_deg);

// The panorama pixel (column, row; continuous, pixel centres at integers) seen along a direction in the
// panorama frame.
Eigen::Vector2d PanoramaPixelOfDirection(const Eigen::Vector3d& direction, int panorama_width, int panorama_height);

// The inverse: the unit direction (panorama frame) through panorama pixel (column, row).
Eigen::Vector3d PanoramaDirectionOfPixel(double column, double row, int panorama_width, int panorama_height);

// The direction (unit, panorama frame) through crop pixel (column, row) of a view.
Eigen::Vector3d CropPixelDirection(const CropView& view, double column, double row, int size, double fov_deg);

// Renders the crop with bilinear interpolation (the panorama wraps around horizontally). A panorama much
// finer than the crop is first reduced with area averaging to about the crop's pixels per degree.
cv::Mat RenderPerspectiveCrop(const cv::Mat& panorama, const CropView& view, int size, double fov_deg);

}  // namespace colmapx
