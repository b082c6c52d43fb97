// Image reading with errors that name the file, and HDR tone mapping.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "model/image_io.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;
using testing::ScratchFolder;

TEST(ImageIo, BadImagesGiveErrorsNamingTheFile) {
  const fs::path folder = ScratchFolder("image_io");
  const std::string tiny = (folder / "tiny.png").string(), gray = (folder / "gray.png").string(),
                    deep = (folder / "deep.png").string(), good = (folder / "good.png").string();
  cv::imwrite(tiny, cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)));
  cv::imwrite(gray, cv::Mat(64, 64, CV_8UC1, cv::Scalar(7)));
  cv::imwrite(deep, cv::Mat(64, 64, CV_16UC3, cv::Scalar(1000, 2000, 3000)));
  cv::imwrite(good, cv::Mat(64, 64, CV_8UC3, cv::Scalar(10, 20, 30)));
  ExpectErrorMentions([&] { ReadColorImage((folder / "missing.png").string()); }, {"missing.png", "no such"});
  ExpectErrorMentions([&] { ReadColorImage(tiny); }, {"tiny.png", "1x1"});
  const cv::Mat gray_as_colour = ReadColorImage(gray);
  ASSERT_EQ(gray_as_colour.type(), CV_8UC3);
  EXPECT_EQ(gray_as_colour.at<cv::Vec3b>(5, 5), cv::Vec3b(7, 7, 7));
  const std::string jpeg = (folder / "photo.jpg").string(), cut = (folder / "cut.jpg").string();
  cv::Mat photo(64, 64, CV_8UC3);
  cv::randu(photo, 0, 255);
  cv::imwrite(jpeg, photo);
  EXPECT_EQ(ReadColorImage(jpeg).type(), CV_8UC3);
  fs::copy_file(jpeg, cut);
  fs::resize_file(cut, fs::file_size(cut) / 2);
  ExpectErrorMentions([&] { ReadColorImage(cut); }, {"cut.jpg", "truncated JPEG"});
  ExpectErrorMentions([&] { ReadColorImage(deep); }, {"deep.png", "16-bit"});
  EXPECT_EQ(ReadColorImage(good).type(), CV_8UC3);
  ExpectErrorMentions([&] { ReadPanorama(good); }, {"good.png", "equirectangular"});
  // Each reader names what it takes: a photo for the network is never an EXR, a panorama may be.
  const std::string text = (folder / "notes.png").string();
  std::ofstream(text) << "not an image\n";
  try {
    ReadColorImage(text);
    ADD_FAILURE() << "a text file was read as an image";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("notes.png: not a readable image (an 8-bit PNG"), std::string::npos);
    EXPECT_EQ(std::string(error.what()).find("EXR"), std::string::npos) << error.what();
  }
  ExpectErrorMentions([&] { ReadPanorama(text); }, {"notes.png", "EXR or a KTX cube map"});
}

TEST(ImageIo, ToneMappingIsMonotoneAndClampsNegatives) {
  cv::Mat hdr(1, 4, CV_32FC3);
  hdr.at<cv::Vec3f>(0, 0) = {-1.0f, -1.0f, -1.0f};
  hdr.at<cv::Vec3f>(0, 1) = {0.1f, 0.1f, 0.1f};
  hdr.at<cv::Vec3f>(0, 2) = {1.0f, 1.0f, 1.0f};
  hdr.at<cv::Vec3f>(0, 3) = {100.0f, 100.0f, 100.0f};
  const cv::Mat ldr = ToneMapHdr(hdr);
  EXPECT_EQ(ldr.at<cv::Vec3b>(0, 0)[1], 0);
  EXPECT_LT(ldr.at<cv::Vec3b>(0, 1)[1], ldr.at<cv::Vec3b>(0, 2)[1]);
  EXPECT_LT(ldr.at<cv::Vec3b>(0, 2)[1], ldr.at<cv::Vec3b>(0, 3)[1]);
  EXPECT_LE(ldr.at<cv::Vec3b>(0, 3)[1], 255);
}

}  // namespace
}  // namespace colmapx
