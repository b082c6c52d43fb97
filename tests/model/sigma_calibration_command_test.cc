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
  // A copy of the shipped weights (one network: the overlap specialist left out, without the mirror
  // ensemble), so that nothing here can touch the repository's.
  const std::string weights = (folder / "weights.pt").string();
  fs::copy_file(ResolveWeightsPath(""), weights);
  nlohmann::json one_network = ReadWeightsSidecar(SidecarPath(ResolveWeightsPath(""))).json;
  one_network.erase("overlap_specialist");
  one_network["mirror_ensemble"] = false;
  WriteRotationSidecar(weights, one_network);
  // The same weights routing to themselves as their overlap specialist: a pair of networks, refused.
  const std::string routed = (folder / "routed.pt").string();
  fs::copy_file(weights, routed);
  nlohmann::json routed_sidecar = one_network;
  routed_sidecar["overlap_specialist"] = {{"weights", "weights.pt"}, {"max_predicted_angle_deg", 75.0}};
  WriteRotationSidecar(routed, routed_sidecar);
  const std::string weights_digest = FileDigest(weights), sidecar_digest = FileDigest(SidecarPath(weights));
  const auto evaluate_with = [&](const std::string& weights_path) {
    return testing::ColmapExtended() + " rotation_model_evaluator --manifest " + manifest + " --weights " +
           weights_path + " --num_threads 1 --calibrate 1 --output_path ";
  };
  const std::string evaluate = evaluate_with(weights);

  for (const auto& [input, target, extra, words] :
       std::vector<std::tuple<std::string, std::string, std::string, std::string>>{
           {weights, weights, "", "new path"},
           {weights, SidecarPath(weights), "", "new path"},
           {weights, (folder / "calibrated.pt").string(), " --max_pairs 9", "at least 100"},
           {routed, (folder / "calibrated.pt").string(), "", "names an overlap specialist"}}) {
    const auto refused = RunCommand(evaluate_with(input) + (folder / "refused").string() +
                                    " --calibrated_weights_path " + target + extra);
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
  EXPECT_FALSE(sidecar.at("sigma_calibration").at("mirror_ensemble").get<bool>());

  // Fitted with the mirror ensemble, the calibration says so and is read back as calibrated.
  const std::string mirrored = (folder / "mirrored.pt").string();
  fs::copy_file(weights, mirrored);
  nlohmann::json mirrored_sidecar = one_network;
  mirrored_sidecar["mirror_ensemble"] = true;
  WriteRotationSidecar(mirrored, mirrored_sidecar);
  const std::string mirrored_calibrated = (folder / "mirrored_calibrated.pt").string();
  const auto mirrored_done = RunCommand(evaluate_with(mirrored) + (folder / "mirrored_report").string() +
                                        " --calibrated_weights_path " + mirrored_calibrated);
  ASSERT_EQ(mirrored_done.exit_code, 0) << mirrored_done.output;
  const WeightsSidecar read_back = ReadWeightsSidecar(SidecarPath(mirrored_calibrated));
  EXPECT_TRUE(read_back.mirror_ensemble);
  EXPECT_TRUE(read_back.calibration.calibrated);
  EXPECT_TRUE(read_back.calibration.mirror_ensemble);
}

}  // namespace
}  // namespace colmapx
