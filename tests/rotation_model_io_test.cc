// Files of the model side: image reading with clear errors, the pair manifest, weights + sidecar
// (bit-identical reload, wrong preset, truncated file), and panorama_pair_generator through the binary.
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "model/image_io.h"
#include "model/pair_manifest.h"
#include "model/rotation_weights.h"
#include "tests/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;
using testing::ScratchFolder;

void ExpectErrorMentions(const std::function<void()>& action, const std::vector<std::string>& words) {
  try {
    action();
    ADD_FAILURE() << "no error";
  } catch (const std::exception& error) {
    for (const std::string& word : words) EXPECT_NE(std::string(error.what()).find(word), std::string::npos) << error.what();
  }
}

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
  ExpectErrorMentions([&] { ReadColorImage(gray); }, {"gray.png", "grayscale"});
  ExpectErrorMentions([&] { ReadColorImage(deep); }, {"deep.png", "16-bit"});
  EXPECT_EQ(ReadColorImage(good).type(), CV_8UC3);
  ExpectErrorMentions([&] { ReadPanorama(good); }, {"good.png", "equirectangular"});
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

TEST(PairManifest, RoundTripsAndRejectsMalformedRows) {
  const fs::path folder = ScratchFolder("pair_manifest");
  PairRecord pair;
  pair.pair_id = "Small_3";
  pair.panorama_id = pair.panorama_id2 = "pano";
  pair.image1 = "images/a.png";
  pair.image2 = "images/b.png";
  pair.view1 = {10, 5};
  pair.view2 = {80, -5};
  pair.cam2_from_cam1 = QuaternionFromRotationMatrix(RotationMatrixFromAngleAxis(Eigen::Vector3d(0, 70 * M_PI / 180, 0)));
  pair.overlap = OverlapClass::kSmall;
  const std::string path = (folder / "pairs.csv").string();
  std::ofstream(path) << PairManifestText({pair}, {"seed=1"});
  const std::vector<PairRecord> read = ReadPairManifest(path);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].pair_id, "Small_3");
  EXPECT_EQ(read[0].image2_path, (folder / "images/b.png").string());
  EXPECT_TRUE(IsSameRotation(read[0].cam2_from_cam1, pair.cam2_from_cam1, 1e-6));
  EXPECT_EQ(read[0].overlap, OverlapClass::kSmall);

  std::string text = PairManifestText({pair}, {});
  text.replace(text.find(",Small"), 6, ",Large");  // a 70 deg pair labelled Large
  std::ofstream(path) << text;
  ExpectErrorMentions([&] { ReadPairManifest(path); }, {"pairs.csv:2", "disagrees"});
  std::ofstream(path) << PairManifestText({}, {}) << "x,y\n";
  ExpectErrorMentions([&] { ReadPairManifest(path); }, {"pairs.csv:2", "columns"});
}

TEST(RotationWeights, ReloadIsBitIdenticalAndBadFilesAreRejected) {
  const fs::path folder = ScratchFolder("rotation_weights");
  torch::manual_seed(4);
  RotationNetwork network(RotationNetworkConfig::Compact());
  network->eval();
  const std::string path = (folder / "compact.pt").string();
  SaveRotationWeights(network, path, {{"training_command", "test"}});
  const LoadedRotationNetwork loaded = LoadRotationWeights(path, "compact");
  EXPECT_EQ(loaded.sidecar.at("training_command"), "test");
  const torch::Tensor a = torch::randn({2, 3, 128, 128}), b = torch::randn({2, 3, 128, 128});
  torch::NoGradGuard no_grad;
  RotationNetwork reloaded = loaded.network;
  EXPECT_TRUE(torch::equal(network(a, b), reloaded(a, b)));

  ExpectErrorMentions([&] { LoadRotationWeights(path, "paper"); }, {"compact.pt", "preset 'compact'", "'paper'"});
  const std::string truncated = (folder / "truncated.pt").string();
  fs::copy_file(path, truncated);
  fs::copy_file(SidecarPath(path), SidecarPath(truncated));
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  ExpectErrorMentions([&] { LoadRotationWeights(truncated); }, {"truncated.pt", "cannot load"});
  fs::remove(SidecarPath(truncated));
  ExpectErrorMentions([&] { LoadRotationWeights(truncated); }, {"truncated.pt.json", "missing sidecar"});
}

TEST(PanoramaPairGenerator, WritesCropsAndAManifestOfTheRequestedClasses) {
  const fs::path folder = ScratchFolder("panorama_pair_generator");
  fs::create_directories(folder / "panoramas");
  cv::Mat panorama(256, 512, CV_8UC3);
  cv::randu(panorama, 0, 255);
  cv::imwrite((folder / "panoramas/noise.png").string(), panorama);
  const std::string output = (folder / "pairs").string();
  const auto result = RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                                 (folder / "panoramas").string() + " --output_path " + output +
                                 " --num_large 3 --num_small 2 --num_none 1 --image_size 64 --seed 5");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const std::vector<PairRecord> pairs = ReadPairManifest(output + "/pairs.csv");
  ASSERT_EQ(pairs.size(), 6u);
  std::map<OverlapClass, int> counts;
  for (const PairRecord& p : pairs) {
    ++counts[p.overlap];
    EXPECT_EQ(ReadColorImage(p.image1_path).cols, 64);
  }
  EXPECT_EQ(counts[OverlapClass::kLarge], 3);
  EXPECT_EQ(counts[OverlapClass::kNone], 1);
  // A folder that is not ours is not overwritten, and nothing is left half-written.
  fs::create_directories(folder / "user_folder");
  const auto refused = RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                                  (folder / "panoramas").string() + " --output_path " + (folder / "user_folder").string());
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("not overwriting"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(folder / "user_folder.partial"));
}

TEST(PanoramaPairGenerator, ThePanoramaListsSplitColumnChoosesThePanoramas) {
  const fs::path folder = ScratchFolder("panorama_pair_generator_split");
  fs::create_directories(folder / "panoramas");
  cv::Mat panorama(128, 256, CV_8UC3);
  cv::randu(panorama, 0, 255);
  std::ofstream list(folder / "panoramas.csv");
  list << "panorama_id,scene_id,kind,view,file,split\n";
  for (const std::string name : {"a", "b", "c"}) {
    cv::imwrite((folder / "panoramas" / (name + ".png")).string(), panorama);
    list << name << "," << name << ",indoor,0,panoramas/" << name << ".png," << (name == "b" ? "test" : "train") << "\n";
  }
  list.close();
  const auto generate = [&](const std::string& split, const std::string& output) {
    return RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                      (folder / "panoramas.csv").string() + " --output_path " + (folder / output).string() +
                      " --split " + split + " --num_large 4 --num_small 0 --num_none 0 --image_size 32");
  };
  const auto test = generate("test", "test_pairs");
  ASSERT_EQ(test.exit_code, 0) << test.output;
  for (const PairRecord& p : ReadPairManifest((folder / "test_pairs/pairs.csv").string())) EXPECT_EQ(p.panorama_id, "b");
  const auto train = generate("train", "train_pairs");
  ASSERT_EQ(train.exit_code, 0) << train.output;
  std::set<std::string> train_panoramas;
  for (const PairRecord& p : ReadPairManifest((folder / "train_pairs/pairs.csv").string())) {
    train_panoramas.insert(p.panorama_id);
  }
  EXPECT_EQ(train_panoramas, (std::set<std::string>{"a", "c"}));
  EXPECT_NE(generate("val", "val_pairs").exit_code, 0);  // no val panorama: an error, not an empty manifest
}

}  // namespace
}  // namespace colmapx
