// rotation_model_evaluator --calibrate through the binary: the calibration goes with a copy of the
// weights to a new path, never into the input weights' sidecar, only from enough pairs, and only once
// the run has succeeded.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/file_digest.h"
#include "model/rotation_weights.h"
#include "model/shipped_weights.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

TEST(SigmaCalibrationCommand, WritesACalibratedCopyAndNeverTheInputWeights) {
  const fs::path folder = testing::ScratchFolder("sigma_calibration_command");
  fs::create_directories(folder / "panoramas");
  cv::Mat panorama(256, 512, CV_8UC3);
  cv::randu(panorama, 0, 255);
  cv::imwrite((folder / "panoramas/noise.png").string(), panorama);
  const std::string manifest = (folder / "pairs/pairs.csv").string();
  ASSERT_EQ(RunCommand(testing::ColmapExtended() + " panorama_pair_generator --input_path " +
                       (folder / "panoramas").string() + " --output_path " + (folder / "pairs").string() +
                       " --num_large 40 --num_small 40 --num_none 40")
                .exit_code,
            0);
  // A copy of the shipped weights, so that nothing here can touch the repository's.
  const std::string weights = (folder / "weights.pt").string();
  fs::copy_file(ResolveWeightsPath(""), weights);
  fs::copy_file(SidecarPath(ResolveWeightsPath("")), SidecarPath(weights));
  const std::string weights_digest = FileDigest(weights), sidecar_digest = FileDigest(SidecarPath(weights));
  const std::string evaluate = testing::ColmapExtended() + " rotation_model_evaluator --manifest " + manifest +
                               " --weights " + weights + " --num_threads 1 --calibrate 1 --output_path ";

  for (const auto& [target, extra, words] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {weights, "", "new path"},
           {SidecarPath(weights), "", "new path"},
           {(folder / "calibrated.pt").string(), " --max_pairs 9", "at least 100"}}) {
    const auto refused =
        RunCommand(evaluate + (folder / "refused").string() + " --calibrated_weights_path " + target + extra);
    EXPECT_NE(refused.exit_code, 0) << target;
    EXPECT_NE(refused.output.find(words), std::string::npos) << refused.output;
    EXPECT_FALSE(fs::exists(folder / "refused"));
    EXPECT_FALSE(fs::exists(folder / "calibrated.pt"));
  }
  const std::string calibrated = (folder / "calibrated.pt").string();
  const auto done = RunCommand(evaluate + (folder / "report").string() + " --calibrated_weights_path " + calibrated);
  ASSERT_EQ(done.exit_code, 0) << done.output;
  EXPECT_EQ(FileDigest(weights), weights_digest);
  EXPECT_EQ(FileDigest(SidecarPath(weights)), sidecar_digest);
  EXPECT_EQ(FileDigest(calibrated), weights_digest);
  std::ifstream stream(SidecarPath(calibrated));
  const nlohmann::json sidecar = nlohmann::json::parse(stream);
  EXPECT_TRUE(sidecar.at("sigma_calibration").at("calibrated").get<bool>());
  EXPECT_EQ(sidecar.at("sigma_calibration").at("weights_digest"), weights_digest);
  EXPECT_EQ(sidecar.at("sigma_calibration").at("manifest_digest"), FileDigest(manifest));
}

}  // namespace
}  // namespace colmapx
