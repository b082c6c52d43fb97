#include "model/image_io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"
#include "model/cube_map.h"

namespace colmapx {
namespace {

// libjpeg decodes a JPEG cut short with a warning and grey rows below the cut: such a file must end with the
// end-of-image marker FF D9 (after any padding zeros).
void RequireCompleteJpeg(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (bytes.size() < 3 || bytes.compare(0, 3, "\xFF\xD8\xFF") != 0) return;
  const size_t end = bytes.find_last_not_of('\0');
  if (end == std::string::npos || end < 1 || bytes.compare(end - 1, 2, "\xFF\xD9") != 0) {
    throw std::runtime_error(path + ": truncated JPEG (no end-of-image marker)");
  }
}

// `readable`: what the caller takes, for the message (a photo for the network is never an EXR).
cv::Mat ReadUnchanged(const std::string& path, const std::string& readable) {
  if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no such image file");
  RequireCompleteJpeg(path);
  // OpenCV 4.6 reads EXR only when this is set before the first EXR is decoded.
  setenv("OPENCV_IO_ENABLE_OPENEXR", "1", /*overwrite=*/0);
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw std::runtime_error(path + ": not a readable image (" + readable + ")");
  return image;
}

double SrgbFromLinear(double linear) {
  return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;
}

}  // namespace

cv::Mat ReadColorImage(const std::string& path, int min_size) {
  const cv::Mat image = ReadUnchanged(path, "an 8-bit PNG, JPEG or other format OpenCV reads");
  if (image.depth() != CV_8U) {
    throw std::runtime_error(path + ": " + std::to_string(8 * image.elemSize1()) +
                             "-bit image; the rotation network reads 8-bit colour images");
  }
  if (image.cols < min_size || image.rows < min_size) {
    throw std::runtime_error(path + ": image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                             " pixels, smaller than " + std::to_string(min_size) + "x" + std::to_string(min_size));
  }
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);  // a grey camera's photo: the same value in every channel
  } else if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = image;
  }
  return bgr;
}

cv::Mat ReadPanorama(const std::string& path) {
  if (std::filesystem::path(path).extension() == ".ktx") {
    const CubeMapFaces faces = ReadKtxCubeMap(path);
    return ToneMapHdr(EquirectangularFromCubeMap(faces, 2 * faces[0].rows));
  }
  cv::Mat image = ReadUnchanged(path, "PNG, JPEG, EXR or a KTX cube map");
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  if (image.depth() == CV_32F || image.depth() == CV_16F || image.depth() == CV_64F) {
    cv::Mat linear;
    image.convertTo(linear, CV_32FC3);
    image = ToneMapHdr(linear);
  } else if (image.depth() == CV_16U) {
    image.convertTo(image, CV_8UC3, 1.0 / 257.0);
  } else if (image.depth() != CV_8U) {
    throw std::runtime_error(path + ": unsupported pixel type for a panorama");
  }
  if (image.cols != 2 * image.rows || image.rows < 16) {
    throw std::runtime_error(path + ": not an equirectangular panorama (" + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + "; width must be twice the height)");
  }
  return image;
}

cv::Mat ToneMapHdr(const cv::Mat& linear_bgr) {
  cv::Mat linear = cv::max(linear_bgr, 0.0);
  std::vector<float> luminance;
  luminance.reserve(linear.total());
  for (int r = 0; r < linear.rows; ++r) {
    for (int c = 0; c < linear.cols; ++c) {
      const cv::Vec3f& p = linear.at<cv::Vec3f>(r, c);
      luminance.push_back(0.0722f * p[0] + 0.7152f * p[1] + 0.2126f * p[2]);
    }
  }
  std::nth_element(luminance.begin(), luminance.begin() + luminance.size() / 2, luminance.end());
  const double exposure = 0.18 / std::max(1e-6f, luminance[luminance.size() / 2]);
  cv::Mat out(linear.size(), CV_8UC3);
  for (int r = 0; r < linear.rows; ++r) {
    for (int c = 0; c < linear.cols; ++c) {
      const cv::Vec3f p = linear.at<cv::Vec3f>(r, c) * exposure;
      const double l = 0.0722 * p[0] + 0.7152 * p[1] + 0.2126 * p[2];
      const double scale = l > 0.0 ? (l / (1.0 + l)) / l : 0.0;
      for (int k = 0; k < 3; ++k) {
        out.at<cv::Vec3b>(r, c)[k] = cv::saturate_cast<uint8_t>(255.0 * SrgbFromLinear(std::min(1.0, p[k] * scale)));
      }
    }
  }
  return out;
}

void WritePngAtomically(const std::string& path, const cv::Mat& image) {
  WriteThroughTemporary(path, [&](const std::string& temporary) {
    if (!cv::imwrite(temporary, image)) throw std::runtime_error(path + ": cannot write the image");
  });
}

}  // namespace colmapx
