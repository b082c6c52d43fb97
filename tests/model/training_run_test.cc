// The trainer command's pieces: manifests concatenated, overlap classes kept, and the options checked
// before any file is read.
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
}

}  // namespace
}  // namespace colmapx
