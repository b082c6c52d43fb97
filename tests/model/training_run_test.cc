// The trainer command's pieces: manifests concatenated, overlap classes kept, and the options checked
// before any file is read.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "model/training_run.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

PairRecord PairOfClass(OverlapClass overlap, double yaw_deg, const std::string& id) {
  PairRecord pair;
  pair.pair_id = id;
  pair.panorama_id = pair.panorama_id2 = "pano";
  pair.image1 = "images/" + id + "_1.png";
  pair.image2 = "images/" + id + "_2.png";
  pair.view2 = {yaw_deg, 0};
  pair.cam2_from_cam1 = QuaternionFromRotationMatrix(RelativeRotationFromYawPitchRoll(yaw_deg, 0, 0));
  pair.overlap = overlap;
  return pair;
}

TEST(TrainingRun, ManifestsConcatenateAndClassesFilter) {
  const fs::path folder = testing::ScratchFolder("training_run");
  const std::string a = (folder / "a.csv").string(), b = (folder / "b.csv").string();
  std::ofstream(a) << PairManifestText({PairOfClass(OverlapClass::kLarge, 20, "Large_0")}, {});
  std::ofstream(b) << PairManifestText(
      {PairOfClass(OverlapClass::kSmall, 60, "Small_0"), PairOfClass(OverlapClass::kNone, 150, "None_0")}, {});
  const std::vector<PairRecord> all = ReadPairManifests(a + "," + b);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(KeepOverlapClasses(all, "all").size(), 3u);
  const std::vector<PairRecord> overlapping = KeepOverlapClasses(all, "Large,Small");
  ASSERT_EQ(overlapping.size(), 2u);
  EXPECT_EQ(overlapping[1].pair_id, "Small_0");
  EXPECT_THROW(KeepOverlapClasses(all, "Large,Huge"), std::invalid_argument);
}

TEST(TrainingRun, NoneShareLeavesOutNonePairsOnly) {
  std::vector<PairRecord> pairs;
  for (int i = 0; i < 30; ++i) {
    const OverlapClass overlap = i % 3 == 0   ? OverlapClass::kLarge
                                 : i % 3 == 1 ? OverlapClass::kSmall
                                              : OverlapClass::kNone;
    pairs.push_back(PairOfClass(overlap,
                                overlap == OverlapClass::kLarge   ? 20
                                : overlap == OverlapClass::kSmall ? 60
                                                                  : 150,
                                "pair_" + std::to_string(i)));
  }
  const auto none_count = [](const std::vector<PairRecord>& kept) {
    return std::count_if(kept.begin(), kept.end(),
                         [](const PairRecord& p) { return p.overlap == OverlapClass::kNone; });
  };
  EXPECT_EQ(LimitNoneShare(pairs, -1, 1).size(), 30u);
  EXPECT_EQ(LimitNoneShare(pairs, 0.5, 1).size(), 30u);  // a third already: nothing to leave out
  EXPECT_EQ(none_count(LimitNoneShare(pairs, 0, 1)), 0);
  const std::vector<PairRecord> kept = LimitNoneShare(pairs, 0.15, 7);
  // 20 overlapping pairs: at most floor(0.15 * 20 / 0.85) = 3 None pairs keep the share <= 15 %.
  ASSERT_EQ(kept.size(), 23u);
  EXPECT_EQ(none_count(kept), 3);
  std::vector<std::string> order;
  for (const PairRecord& p : kept) order.push_back(p.pair_id);
  EXPECT_TRUE(std::is_sorted(order.begin(), order.end(), [](const std::string& a, const std::string& b) {
    return std::stoi(a.substr(5)) < std::stoi(b.substr(5));
  }));
  std::vector<std::string> other_seed;
  for (const PairRecord& p : LimitNoneShare(pairs, 0.15, 8)) other_seed.push_back(p.pair_id);
  EXPECT_NE(order, other_seed);  // the subset is the seed's
  std::vector<std::string> same_seed;
  for (const PairRecord& p : LimitNoneShare(pairs, 0.15, 7)) same_seed.push_back(p.pair_id);
  EXPECT_EQ(order, same_seed);
}

TEST(TrainingRun, AnOutputThatIsAnInputIsRefusedAndTheInputKept) {
  const std::filesystem::path folder = testing::ScratchFolder("training_run_output_is_input");
  const std::string manifest = (folder / "pairs.csv").string(), weights = (folder / "init.pt").string();
  for (const std::string& path : {manifest, weights, weights + ".json"}) std::ofstream(path) << "user data\n";
  TrainingRunOptions options;
  options.init_weights = weights;
  for (const std::string& output : {manifest, weights, weights + ".json", folder.string()}) {
    testing::ExpectErrorMentions([&] { RunTrainingStage(manifest, output, "", options); }, {"is or holds the input"});
  }
  for (const std::string& path : {manifest, weights, weights + ".json"}) {
    std::ifstream stream(path);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(stream), {}), "user data\n") << path;
  }
}

TEST(TrainingRun, OptionsAreCheckedBeforeAnyFileIsRead) {
  TrainingRunOptions options;
  EXPECT_NO_THROW(options.Check());
  options.architecture = "densecorrvol";
  options.init_backbone_weights = "x.pt";
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--init_backbone_weights"});
  options = TrainingRunOptions();
  options.preset = "huge";
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = TrainingRunOptions();
  options.training.validate_every = 0;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--validate_every", "> 0"});
  options = TrainingRunOptions();
  options.training.final_lr_fraction = 2.0;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--final_lr_fraction"});
  options = TrainingRunOptions();
  options.none_share = 1.5;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--none_share", "1.5"});
  options = TrainingRunOptions();
  options.bin_label_sigma_deg = -1;
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--bin_label_sigma_deg", "-1"});
  options.bin_label_sigma_deg = 10;  // the quaternion head has no bins
  testing::ExpectErrorMentions([&] { options.Check(); }, {"--bin_label_sigma_deg", "yaw_pitch_bins"});
  options.preset = "compact:head=yaw_pitch_bins";
  EXPECT_NO_THROW(options.Check());
  options = TrainingRunOptions();
  options.architecture = "densecorrvol";
  options.bin_label_sigma_deg = 10;
  EXPECT_NO_THROW(options.Check());
}

}  // namespace
}  // namespace colmapx
