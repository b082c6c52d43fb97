// panorama_pair_generator through the binary: crops and a manifest of the requested classes, the
// panorama list's split column, and a user's folder that is not a pair folder left alone.
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "model/image_io.h"
#include "model/pair_manifest.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;
using testing::ScratchFolder;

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
  const auto refused =
      RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                 (folder / "panoramas").string() + " --output_path " + (folder / "user_folder").string());
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.output.find("not overwriting"), std::string::npos) << refused.output;
  EXPECT_EQ(testing::EntriesStartingWith(folder, "user_folder."), std::vector<std::string>());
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
    list << name << "," << name << ",indoor,0,panoramas/" << name << ".png," << (name == "b" ? "test" : "train")
         << "\n";
  }
  list.close();
  const auto generate = [&](const std::string& split, const std::string& output) {
    return RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                      (folder / "panoramas.csv").string() + " --output_path " + (folder / output).string() +
                      " --split " + split + " --num_large 4 --num_small 0 --num_none 0 --image_size 32");
  };
  const auto test = generate("test", "test_pairs");
  ASSERT_EQ(test.exit_code, 0) << test.output;
  for (const PairRecord& p : ReadPairManifest((folder / "test_pairs/pairs.csv").string()))
    EXPECT_EQ(p.panorama_id, "b");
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
