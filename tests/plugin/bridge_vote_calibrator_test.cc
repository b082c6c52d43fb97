// bridge_vote_calibrator through colmap-extended on a manifest and predictions written here: three
// panoramas whose network priors are right and one whose priors all name the same wrong quarter turn, so
// that the largest weight at which no decisive vote is wrong is known (0.5 of the weights tried).
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;

struct Files {
  fs::path folder, manifest, predictions;
};

std::string QuaternionFields(const Eigen::Matrix3d& R) {
  const QuaternionWxyz q = QuaternionFromRotationMatrix(R);
  std::ostringstream fields;
  fields.precision(12);
  fields << q[0] << "," << q[1] << "," << q[2] << "," << q[3];
  return fields.str();
}

// Three no-overlap pairs per panorama; the priors of panorama "p3" are a quarter turn about up off.
Files WriteFiles(const std::string& name, const std::string& second_method = "") {
  Files files{testing::ScratchFolder(name), {}, {}};
  files.manifest = files.folder / "pairs.csv";
  files.predictions = files.folder / "predictions.csv";
  std::ofstream manifest(files.manifest), predictions(files.predictions);
  manifest << "# written by the test\n"
              "pair_id,panorama_id,panorama_id2,image1,image2,yaw1_deg,pitch1_deg,yaw2_deg,pitch2_deg,qw,qx,qy,qz,"
              "overlap\n";
  predictions << "method,pair_id,overlap,has_estimate,qw,qx,qy,qz,error_deg,sigma_deg,swap_disagreement_deg,"
                 "yaw_error_deg,tilt_error_deg\n";
  const Eigen::Matrix3d quarter_turn = Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d(0, -1, 0)).toRotationMatrix();
  for (int panorama = 0; panorama < 4; ++panorama) {
    for (int k = 0; k < 3; ++k) {
      const double yaw1 = 40.0 * k - 60.0, pitch1 = 5.0 * k, yaw2 = yaw1 + 150.0, pitch2 = -10.0;
      const Eigen::Matrix3d cam1 = PanoramaCropCamFromWorld(DegToRad(yaw1), DegToRad(pitch1));
      const Eigen::Matrix3d cam2 = PanoramaCropCamFromWorld(DegToRad(yaw2), DegToRad(pitch2));
      const Eigen::Matrix3d truth = RelativeRotation(cam1, cam2);
      const Eigen::Matrix3d estimate = panorama == 3 ? Eigen::Matrix3d(cam2 * quarter_turn * cam1.transpose()) : truth;
      const std::string id = "None_" + std::to_string(3 * panorama + k);
      manifest << id << ",p" << panorama << ",p" << panorama << ",images/" << id << "_1.png,images/" << id << "_2.png,"
               << yaw1 << "," << pitch1 << "," << yaw2 << "," << pitch2 << "," << QuaternionFields(truth) << ",None\n";
      for (const std::string& method : {std::string("network test"), second_method}) {
        if (method.empty()) continue;
        predictions << method << "," << id << ",None,1," << QuaternionFields(estimate) << ",0,10,0,0,0\n";
      }
    }
  }
  return files;
}

testing::CommandResult Calibrate(const Files& files, const std::string& more = "") {
  return testing::RunCommand(testing::ColmapExtended() + " bridge_vote_calibrator --manifest " +
                             files.manifest.string() + " --predictions " + files.predictions.string() + " " + more);
}

TEST(BridgeVoteCalibrator, FindsTheLargestWeightAtWhichNoDecisiveVoteIsWrong) {
  const Files files = WriteFiles("BridgeVoteCalibrator");
  const fs::path output = files.folder / "votes.md";
  const testing::CommandResult run = Calibrate(files, "--output_path " + output.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("12 None pairs of 4 panoramas"), std::string::npos) << run.output;
  // Each subset of 2 or 3 pairs of p3 decides wrong at weight 1: 4 of the 16 decisive votes.
  EXPECT_NE(run.output.find("**4 of 16**"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("no decisive vote is wrong: **0.50**"), std::string::npos) << run.output;
  std::ifstream written(output);
  std::stringstream text;
  text << written.rdbuf();
  EXPECT_NE(run.output.find(text.str()), std::string::npos);

  // At the bridger's weight (0.3) p3's three priors do not decide; with a 100 times smaller outlier
  // probability they do, and a script that asks for a safe default is told so.
  EXPECT_EQ(Calibrate(files, "--require_safe_default 1").exit_code, 0);
  const testing::CommandResult strict =
      Calibrate(files, "--require_safe_default 1 --Bridging.candidate_outlier_probability 0.0001");
  EXPECT_NE(strict.exit_code, 0);
  EXPECT_NE(
      strict.output.find(files.predictions.string() + ": 1 of 4 decisive votes wrong at the bridger's weight 0.30"),
      std::string::npos)
      << strict.output;
}

TEST(BridgeVoteCalibrator, BadInputIsRefusedNamingTheProblem) {
  const Files two_methods = WriteFiles("BridgeVoteCalibrator_two_methods", "network other");
  testing::CommandResult run = Calibrate(two_methods);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find(two_methods.predictions.string() + ": predictions of 2 methods"), std::string::npos)
      << run.output;

  const Files missing = WriteFiles("BridgeVoteCalibrator_missing");
  std::ofstream(missing.predictions, std::ios::trunc)
      << "method,pair_id,overlap,has_estimate,qw,qx,qy,qz,error_deg,sigma_deg,swap_disagreement_deg,"
         "yaw_error_deg,tilt_error_deg\n"
         "network test,None_0,None,1,1,0,0,0,0,10,0,0,0\n";
  run = Calibrate(missing);
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("no prediction for pair None_1"), std::string::npos) << run.output;

  const Files options = WriteFiles("BridgeVoteCalibrator_options");
  const fs::path output = options.folder / "votes.md";
  run = Calibrate(options, "--weights_to_try 1,1.5 --output_path " + output.string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--weights_to_try must be in [0, 1] (got 1.5)"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(output));
  run = Calibrate(options, "--output_path " + options.manifest.string());
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find(options.manifest.string()), std::string::npos) << run.output;
}

}  // namespace
}  // namespace colmapx
