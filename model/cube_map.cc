#include "model/cube_map.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "model/panorama_crops.h"

namespace colmapx {
namespace {

constexpr unsigned char kKtxIdentifier[12] = {0xAB, 0x4B, 0x54, 0x58, 0x20, 0x31, 0x31, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A};
constexpr uint32_t kEndianness = 0x04030201;
constexpr uint32_t kGlR11fG11fB10f = 0x8C3A;
constexpr uint32_t kGlRgb = 0x1907;
constexpr uint32_t kGlUnsignedInt10f11f11fRev = 0x8C3B;

struct KtxHeader {
  unsigned char identifier[12];
  uint32_t endianness, gl_type, gl_type_size, gl_format, gl_internal_format, gl_base_internal_format;
  uint32_t pixel_width, pixel_height, pixel_depth, number_of_array_elements, number_of_faces;
  uint32_t number_of_mipmap_levels, bytes_of_key_value_data;
};
static_assert(sizeof(KtxHeader) == 64, "KTX 1.1 header is 64 bytes");

// An unsigned float of `mantissa_bits` and a 5-bit exponent (bias 15), as in R11F_G11F_B10F.
float UnpackSmallFloat(uint32_t bits, int mantissa_bits) {
  const uint32_t mantissa = bits & ((1u << mantissa_bits) - 1u);
  const int exponent = static_cast<int>((bits >> mantissa_bits) & 31u);
  const double fraction = static_cast<double>(mantissa) / (1u << mantissa_bits);
  if (exponent == 0) return static_cast<float>(std::ldexp(fraction, -14));
  if (exponent == 31) return mantissa == 0 ? 65024.0f : 0.0f;  // infinity -> largest finite; NaN -> black
  return static_cast<float>(std::ldexp(1.0 + fraction, exponent - 15));
}

uint32_t PackSmallFloat(float value, int mantissa_bits) {
  if (!(value > 0.0f)) return 0;
  const double scale = 1u << mantissa_bits;
  int e = 0;
  const double m = std::frexp(static_cast<double>(value), &e);  // value = m * 2^e, m in [0.5, 1)
  int exponent = e + 14;
  if (exponent <= 0) {
    const auto mantissa = static_cast<uint32_t>(std::lround(std::ldexp(value, 14) * scale));
    return std::min<uint32_t>(mantissa, (1u << mantissa_bits) - 1u);
  }
  auto mantissa = static_cast<uint32_t>(std::lround((2.0 * m - 1.0) * scale));
  if (mantissa == (1u << mantissa_bits)) mantissa = 0, ++exponent;
  if (exponent >= 31) return (30u << mantissa_bits) | ((1u << mantissa_bits) - 1u);
  return (static_cast<uint32_t>(exponent) << mantissa_bits) | mantissa;
}

cv::Vec3f UnpackR11G11B10(uint32_t word) {
  const float r = UnpackSmallFloat(word & 0x7FFu, 6);
  const float g = UnpackSmallFloat((word >> 11) & 0x7FFu, 6);
  const float b = UnpackSmallFloat(word >> 22, 5);
  return {b, g, r};  // BGR, OpenCV's order
}

uint32_t PackR11G11B10(const cv::Vec3f& bgr) {
  return PackSmallFloat(bgr[2], 6) | (PackSmallFloat(bgr[1], 6) << 11) | (PackSmallFloat(bgr[0], 5) << 22);
}

// The face and its continuous pixel (column, row; centres at integers) that GL samples along `g`.
int CubeFaceOfDirection(const Eigen::Vector3d& g, int size, double* column, double* row) {
  const Eigen::Vector3d a = g.cwiseAbs();
  int face = 0;
  double sc = 0.0, tc = 0.0, major = 0.0;
  if (a.x() >= a.y() && a.x() >= a.z()) {
    face = g.x() > 0 ? 0 : 1, sc = g.x() > 0 ? -g.z() : g.z(), tc = -g.y(), major = a.x();
  } else if (a.y() >= a.z()) {
    face = g.y() > 0 ? 2 : 3, sc = g.x(), tc = g.y() > 0 ? g.z() : -g.z(), major = a.y();
  } else {
    face = g.z() > 0 ? 4 : 5, sc = g.z() > 0 ? g.x() : -g.x(), tc = -g.y(), major = a.z();
  }
  *column = 0.5 * (sc / major + 1.0) * size - 0.5;
  *row = 0.5 * (tc / major + 1.0) * size - 0.5;
  return face;
}

cv::Vec3f SampleBilinearClamped(const cv::Mat& face, double column, double row) {
  const double c = std::clamp(column, 0.0, face.cols - 1.0), r = std::clamp(row, 0.0, face.rows - 1.0);
  const int c0 = static_cast<int>(c), r0 = static_cast<int>(r);
  const int c1 = std::min(c0 + 1, face.cols - 1), r1 = std::min(r0 + 1, face.rows - 1);
  const float fc = static_cast<float>(c - c0), fr = static_cast<float>(r - r0);
  const cv::Vec3f top = face.at<cv::Vec3f>(r0, c0) * (1 - fc) + face.at<cv::Vec3f>(r0, c1) * fc;
  const cv::Vec3f bottom = face.at<cv::Vec3f>(r1, c0) * (1 - fc) + face.at<cv::Vec3f>(r1, c1) * fc;
  return top * (1 - fr) + bottom * fr;
}

}  // namespace

CubeMapFaces ReadKtxCubeMap(const std::string& path) {
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw std::runtime_error(path + ": cannot open the cube map");
  KtxHeader header{};
  if (!stream.read(reinterpret_cast<char*>(&header), sizeof(header)) ||
      std::memcmp(header.identifier, kKtxIdentifier, sizeof(kKtxIdentifier)) != 0) {
    throw std::runtime_error(path + ": not a KTX 1.1 file");
  }
  if (header.endianness != kEndianness) throw std::runtime_error(path + ": big-endian KTX is not supported");
  if (header.gl_internal_format != kGlR11fG11fB10f) {
    throw std::runtime_error(path + ": KTX internal format " + std::to_string(header.gl_internal_format) +
                             " is not GL_R11F_G11F_B10F (0x8C3A)");
  }
  if (header.number_of_faces != 6 || header.pixel_width != header.pixel_height || header.pixel_width == 0 ||
      header.pixel_width > 16384 || header.pixel_depth > 1 || header.number_of_array_elements > 1) {
    throw std::runtime_error(path + ": not a cube map of six square faces");
  }
  stream.seekg(sizeof(header) + header.bytes_of_key_value_data);
  uint32_t image_size = 0;
  stream.read(reinterpret_cast<char*>(&image_size), sizeof(image_size));
  const int size = static_cast<int>(header.pixel_width);
  std::vector<uint32_t> words(static_cast<size_t>(size) * size);
  CubeMapFaces faces;
  for (cv::Mat& face : faces) {
    if (!stream.read(reinterpret_cast<char*>(words.data()), static_cast<std::streamsize>(words.size() * 4))) {
      throw std::runtime_error(path + ": truncated KTX cube map");
    }
    face.create(size, size, CV_32FC3);
    for (int r = 0; r < size; ++r) {
      for (int c = 0; c < size; ++c) face.at<cv::Vec3f>(r, c) = UnpackR11G11B10(words[r * size + c]);
    }
  }
  return faces;
}

void WriteKtxCubeMap(const std::string& path, const CubeMapFaces& faces) {
  const int size = faces[0].rows;
  KtxHeader header{};
  std::memcpy(header.identifier, kKtxIdentifier, sizeof(kKtxIdentifier));
  header.endianness = kEndianness;
  header.gl_type = kGlUnsignedInt10f11f11fRev;
  header.gl_type_size = 4;
  header.gl_format = kGlRgb;
  header.gl_internal_format = kGlR11fG11fB10f;
  header.gl_base_internal_format = kGlRgb;
  header.pixel_width = header.pixel_height = static_cast<uint32_t>(size);
  header.number_of_faces = 6;
  header.number_of_mipmap_levels = 1;
  std::ofstream stream(path, std::ios::binary);
  stream.write(reinterpret_cast<const char*>(&header), sizeof(header));
  const uint32_t image_size = static_cast<uint32_t>(size) * size * 4;
  stream.write(reinterpret_cast<const char*>(&image_size), sizeof(image_size));
  for (const cv::Mat& face : faces) {
    for (int r = 0; r < size; ++r) {
      for (int c = 0; c < size; ++c) {
        const uint32_t word = PackR11G11B10(face.at<cv::Vec3f>(r, c));
        stream.write(reinterpret_cast<const char*>(&word), sizeof(word));
      }
    }
  }
  if (!stream) throw std::runtime_error(path + ": cannot write the cube map");
}

cv::Mat EquirectangularFromCubeMap(const CubeMapFaces& faces, int height) {
  const int width = 2 * height, size = faces[0].rows;
  cv::Mat panorama(height, width, CV_32FC3);
  for (int row = 0; row < height; ++row) {
    for (int column = 0; column < width; ++column) {
      const Eigen::Vector3d d = PanoramaDirectionOfPixel(column, row, width, height);
      double face_column = 0.0, face_row = 0.0;
      const int face = CubeFaceOfDirection({d.x(), -d.y(), -d.z()}, size, &face_column, &face_row);
      panorama.at<cv::Vec3f>(row, column) = SampleBilinearClamped(faces[face], face_column, face_row);
    }
  }
  return panorama;
}

}  // namespace colmapx
