// Reading images for the rotation network and its data generator, with errors that name the file.
#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace colmapx {

// An 8-bit, 3-channel (BGR) image of at least `min_size` pixels per side (a grayscale image with its value in
// every channel). Throws std::runtime_error naming the file when it is missing, unreadable, a truncated
// JPEG, not 8-bit (e.g. 16-bit PNG) or too small.
cv::Mat ReadColorImage(const std::string& path, int min_size = 16);

// An equirectangular panorama (width = 2 x height) as 8-bit BGR. PNG and JPEG as they are; EXR (and other
// floating-point images) tone-mapped by ToneMapHdr; a KTX cube map (.ktx, model/cube_map.h) converted to
// an equirectangular panorama twice the face size high, then tone-mapped. Throws std::runtime_error naming
// the file.
cv::Mat ReadPanorama(const std::string& path);

// The project's one tone-mapping operator for HDR panoramas: negatives (DWA compression artefacts) clamped
// to 0, exposure scaled so that the median luminance becomes 0.18, Reinhard L / (1 + L) on luminance with
// the colour ratios kept, then the sRGB transfer curve, to 8 bits.
cv::Mat ToneMapHdr(const cv::Mat& linear_bgr);

// Writes a PNG via a temporary file and a rename; throws std::runtime_error naming the path.
void WritePngAtomically(const std::string& path, const cv::Mat& image);

}  // namespace colmapx
