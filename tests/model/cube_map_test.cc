// KTX cube maps -> equirectangular panoramas, checked against the OpenGL specification's face table written
// out independently (face pixel -> direction), and on a real cube map of Debian open3d-gui-data.
#include "model/cube_map.h"

#include <gtest/gtest.h>

#include <fstream>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "model/image_io.h"
#include "model/panorama_crops.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

// OpenGL 4.6, table 8.19, inverted: the direction through face pixel (s, t) in [-1, 1]^2 (t down the rows).
Eigen::Vector3d GlDirectionOfFacePixel(int face, double s, double t) {
  switch (face) {
    case 0:
      return {1, -t, -s};
    case 1:
      return {-1, -t, s};
    case 2:
      return {s, 1, t};
    case 3:
      return {s, -1, -t};
    case 4:
      return {s, -t, 1};
    default:
      return {-s, -t, -1};
  }
}

// A smooth colour of the GL direction, exactly representable enough for R11G11B10F comparisons.
cv::Vec3f ColourOfGlDirection(const Eigen::Vector3d& g) {
  const Eigen::Vector3d d = g.normalized();
  return {static_cast<float>(1.0 + d.x()), static_cast<float>(1.0 + d.y()), static_cast<float>(1.0 + d.z())};
}

CubeMapFaces FacesColouredByDirection(int size) {
  CubeMapFaces faces;
  for (int face = 0; face < 6; ++face) {
    faces[face].create(size, size, CV_32FC3);
    for (int r = 0; r < size; ++r) {
      for (int c = 0; c < size; ++c) {
        const double s = 2.0 * (c + 0.5) / size - 1.0, t = 2.0 * (r + 0.5) / size - 1.0;
        faces[face].at<cv::Vec3f>(r, c) = ColourOfGlDirection(GlDirectionOfFacePixel(face, s, t));
      }
    }
  }
  return faces;
}

TEST(CubeMap, KtxRoundTripKeepsValuesToTheFormatsPrecision) {
  CubeMapFaces faces = FacesColouredByDirection(8);
  faces[3].at<cv::Vec3f>(2, 5) = {1e-6f, 40000.0f, -3.0f};  // tiny (denormal), large, negative (-> 0)
  const std::string path = (testing::ScratchFolder("cube_map_round_trip") / "faces.ktx").string();
  WriteKtxCubeMap(path, faces);
  const CubeMapFaces read = ReadKtxCubeMap(path);
  for (int face = 0; face < 6; ++face) {
    ASSERT_EQ(read[face].size(), faces[face].size());
    for (int r = 0; r < 8; ++r) {
      for (int c = 0; c < 8; ++c) {
        for (int k = 0; k < 3; ++k) {
          const float expected = std::max(0.0f, faces[face].at<cv::Vec3f>(r, c)[k]);
          // 5-bit (blue) / 6-bit mantissas: relative error <= 2^-6 / 2^-7; denormals within half a step (2^-20 for
          // blue).
          EXPECT_NEAR(read[face].at<cv::Vec3f>(r, c)[k], expected, expected / 60.0 + 1e-6)
              << face << " " << r << " " << c;
        }
      }
    }
  }
}

TEST(CubeMap, PanoramaPixelsSampleTheFaceOfTheirGlDirection) {
  const CubeMapFaces faces = FacesColouredByDirection(64);
  const cv::Mat panorama = EquirectangularFromCubeMap(faces, 64);
  ASSERT_EQ(panorama.cols, 128);
  ASSERT_EQ(panorama.rows, 64);
  double worst = 0.0;
  for (int r = 0; r < panorama.rows; ++r) {
    for (int c = 0; c < panorama.cols; ++c) {
      const Eigen::Vector3d d = PanoramaDirectionOfPixel(c, r, panorama.cols, panorama.rows);
      const cv::Vec3f expected = ColourOfGlDirection({d.x(), -d.y(), -d.z()});
      worst = std::max(worst, cv::norm(panorama.at<cv::Vec3f>(r, c) - expected, cv::NORM_INF));
    }
  }
  // Bilinear sampling of a smooth field on 64-pixel faces; a wrong face or axis is off by ~1.
  EXPECT_LT(worst, 0.05);
}

TEST(CubeMap, PanoramaPixelDirectionInvertsDirectionPixel) {
  for (const Eigen::Vector3d& d :
       {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, -1, 0.3), Eigen::Vector3d(-2, 0.5, -1)}) {
    const Eigen::Vector2d pixel = PanoramaPixelOfDirection(d, 512, 256);
    EXPECT_LT((PanoramaDirectionOfPixel(pixel.x(), pixel.y(), 512, 256) - d.normalized()).norm(), 1e-9);
  }
}

TEST(CubeMap, RealOpen3dSkyboxBecomesASeamlessPanorama) {
  const auto path = testing::DataPackagesFolder() / "usr/share/open3d-gui/resources/pillars_skybox.ktx";
  ASSERT_TRUE(std::filesystem::exists(path)) << path << ": run scripts/install_deps.sh";
  const cv::Mat panorama = ReadPanorama(path.string());
  ASSERT_EQ(panorama.rows, 512);
  ASSERT_EQ(panorama.cols, 1024);
  cv::Mat gray;
  cv::cvtColor(panorama, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(gray, CV_32F);
  const auto column_difference = [&](int a, int b) { return cv::mean(cv::abs(gray.col(a) - gray.col(b)))[0]; };
  // The wrap-around seam is as smooth as any neighbouring columns; unrelated columns differ far more.
  const double seam = column_difference(0, gray.cols - 1);
  const double neighbours = column_difference(300, 301), unrelated = column_difference(0, gray.cols / 2);
  EXPECT_LT(seam, 2.0 * neighbours + 1.0);
  EXPECT_GT(unrelated, 4.0 * seam);
}

TEST(CubeMap, BadKtxFilesAreRefusedNamingTheFile) {
  const auto folder = testing::ScratchFolder("cube_map_bad");
  const std::string not_ktx = (folder / "not.ktx").string();
  std::ofstream(not_ktx) << "hello";
  try {
    ReadKtxCubeMap(not_ktx);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(not_ktx + ": not a KTX"), std::string::npos) << error.what();
  }
  const std::string truncated = (folder / "truncated.ktx").string();
  WriteKtxCubeMap(truncated, FacesColouredByDirection(8));
  std::filesystem::resize_file(truncated, 64 + 4 + 8 * 8 * 4 * 3);
  EXPECT_THROW(ReadKtxCubeMap(truncated), std::runtime_error);
}

}  // namespace
}  // namespace colmapx
