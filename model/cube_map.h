// HDR cube maps (KTX 1.1, six square faces of GL_R11F_G11F_B10F, e.g. Debian open3d-gui-data's skyboxes)
// converted to equirectangular panoramas, so that the crop generator treats them like any panorama.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

namespace colmapx {

// Faces in KTX / OpenGL order +X, -X, +Y, -Y, +Z, -Z, each square CV_32FC3 (BGR, linear), rows top-down.
using CubeMapFaces = std::array<cv::Mat, 6>;

// Reads the first mip level. Throws std::runtime_error naming the file when it is not KTX 1.1, not a cube
// map, not R11F_G11F_B10F or truncated.
CubeMapFaces ReadKtxCubeMap(const std::string& path);

// Writes `faces` as a KTX 1.1 R11F_G11F_B10F cube map (values quantized to that format; negatives -> 0).
void WriteKtxCubeMap(const std::string& path, const CubeMapFaces& faces);

// Samples the faces with OpenGL's cube-map rule (major axis, then s/t on the face) into a panorama of
// 2*height x height pixels in the panorama frame of model/panorama_crops.h (x right, y down, z forward),
// with GL direction = (x, -y, -z): a rotation, so the converted sphere is not mirrored in our frame any
// more than the cube map is in GL's.
cv::Mat EquirectangularFromCubeMap(const CubeMapFaces& faces, int height);

}  // namespace colmapx
