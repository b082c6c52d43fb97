// Export formats of rotation priors: hand-derived examples of each convention, round trips, bad input.
#include "priors/prior_formats.h"
#include "common/units.h"

#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "tests/support/synthetic_view_graph.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

constexpr double kDeg = DegToRad(1.0);

// A prior of 90 deg about camera 1's x axis (camera 2 looks down): R = Rx(90).
NamedRotationPrior TiltPrior() {
  NamedRotationPrior prior;
  prior.image_name1 = "a.png";
  prior.image_name2 = "b.png";
  prior.cam2_from_cam1 = QuaternionWxyz(std::sqrt(0.5), std::sqrt(0.5), 0, 0);
  prior.sigma_rad = 5.0 * kDeg;
  prior.source = "net:abc123";
  prior.score = 0.5;
  return prior;
}

std::function<std::string(const std::string&)> Reader(const PriorFiles& files) {
  return [files](const std::string& name) {
    const auto it = files.find(name);
    if (it == files.end()) throw std::runtime_error(name + ": cannot read");
    return it->second;
  };
}

std::vector<std::string> DataLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  }
  return lines;
}

std::vector<double> Numbers(const std::string& line, size_t skip_words) {
  std::istringstream in(line);
  std::string word;
  for (size_t i = 0; i < skip_words; ++i) in >> word;
  std::vector<double> numbers;
  double value;
  while (in >> value) numbers.push_back(value);
  return numbers;
}

TEST(PriorFormats, GlomapLineIsCam2FromCam1WithSigmaAndSource) {
  const PriorFiles files = WritePriorFiles(PriorFormat::kGlomap, {TiltPrior()}, 0.1);
  const auto lines = DataLines(files.at("relative_poses.txt"));
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].substr(0, 12), "a.png b.png ");
  const std::vector<double> values = Numbers(lines[0], 2);  // stops at the source column
  ASSERT_EQ(values.size(), 8u);
  EXPECT_NEAR(values[0], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(values[1], std::sqrt(0.5), 1e-15);
  EXPECT_EQ(values[2], 0.0);
  EXPECT_EQ(values[3], 0.0);
  EXPECT_NEAR(values[7], 5.0, 1e-12);
  EXPECT_NE(lines[0].find(" net:abc123"), std::string::npos);
}

TEST(PriorFormats, OneDsfmUsesBundlerAxesAndRiRjTranspose) {
  const PriorFiles files = WritePriorFiles(PriorFormat::kOneDsfm, {TiltPrior()}, 0.1);
  EXPECT_EQ(files.at("list.txt"), "a.png\nb.png\n");
  const std::vector<double> values = Numbers(DataLines(files.at("EGs.txt"))[0], 0);
  ASSERT_EQ(values.size(), 2u + 9u + 3u);
  EXPECT_EQ(values[0], 0);
  EXPECT_EQ(values[1], 1);
  // By hand: D Rx(90)^T D with D = diag(1, -1, -1) is Rx(-90) = [[1,0,0],[0,0,1],[0,-1,0]].
  const double expected[9] = {1, 0, 0, 0, 0, 1, 0, -1, 0};
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(values[2 + k], expected[k], 1e-15) << k;

  // Independently: Bundler world->camera rotations are D * R_colmap, and 1DSfM's R_ij = R_i R_j^T.
  std::mt19937 rng(3);
  const Eigen::Matrix3d R1 = testing::RandomRotation(&rng), R2 = testing::RandomRotation(&rng);
  NamedRotationPrior prior = TiltPrior();
  prior.cam2_from_cam1 = QuaternionFromRotationMatrix(RelativeRotation(R1, R2));
  const std::vector<double> random =
      Numbers(DataLines(WritePriorFiles(PriorFormat::kOneDsfm, {prior}, 0.1).at("EGs.txt"))[0], 0);
  const Eigen::Matrix3d D = Eigen::Vector3d(1, -1, -1).asDiagonal();
  const Eigen::Matrix3d R_ij = (D * R1) * (D * R2).transpose();
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(random[2 + k], R_ij(k / 3, k % 3), 1e-12) << k;
}

TEST(PriorFormats, G2oMeasurementIsTheRelativePoseOfWorldFromBodyPoses) {
  std::mt19937 rng(4);
  const Eigen::Matrix3d R1 = testing::RandomRotation(&rng), R2 = testing::RandomRotation(&rng);  // cam_from_world
  NamedRotationPrior prior = TiltPrior();
  prior.cam2_from_cam1 = QuaternionFromRotationMatrix(RelativeRotation(R1, R2));
  const PriorFiles files = WritePriorFiles(PriorFormat::kG2o, {prior}, 0.1);
  EXPECT_EQ(files.at("names.txt"), "a.png\nb.png\n");
  const auto lines = DataLines(files.at("priors.g2o"));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1");
  ASSERT_EQ(lines[2].rfind("EDGE_SE3:QUAT 0 1 ", 0), 0u);
  const std::vector<double> values = Numbers(lines[2], 1);
  ASSERT_EQ(values.size(), 2u + 7u + 21u);
  // g2o: T = world_from_body, measurement T1^-1 T2; its rotation is R1 R2^T.
  const Eigen::Matrix3d expected = R1 * R2.transpose();
  const QuaternionWxyz q(values[8], values[5], values[6], values[7]);  // stored x y z w
  EXPECT_LT((RotationMatrixFromQuaternion(q) - expected).norm(), 1e-12);
  // Information: [translation (eps), vec(q) (4 / sigma^2)], upper triangle row by row.
  EXPECT_NEAR(values[9 + 0], 1e-6, 1e-18);
  EXPECT_NEAR(values[9 + 15], 4.0 / (prior.sigma_rad * prior.sigma_rad), 1e-6);
  EXPECT_NEAR(values[9 + 20], 4.0 / (prior.sigma_rad * prior.sigma_rad), 1e-6);
  EXPECT_EQ(values[9 + 1], 0.0);
}

TEST(PriorFormats, EveryFormatRoundTrips) {
  std::mt19937 rng(5);
  std::vector<NamedRotationPrior> priors;
  for (int k = 0; k < 10; ++k) {
    NamedRotationPrior prior;
    prior.image_name1 = "img" + std::to_string(k) + ".png";
    prior.image_name2 = "img" + std::to_string((k * 7 + 3) % 11) + ".png";
    prior.cam2_from_cam1 = QuaternionFromRotationMatrix(testing::RandomRotation(&rng));
    prior.sigma_rad = (1.0 + k) * kDeg;
    prior.source = "net:w" + std::to_string(k);
    prior.score = 0.1 * k;
    priors.push_back(prior);
  }
  for (const char* name : {"glomap", "1dsfm", "g2o", "json"}) {
    const PriorFormat format = PriorFormatFromName(name);
    const auto read = ReadPriorFiles(format, Reader(WritePriorFiles(format, priors, 0.1)));
    ASSERT_EQ(read.size(), priors.size()) << name;
    for (size_t k = 0; k < priors.size(); ++k) {
      EXPECT_EQ(read[k].image_name1, priors[k].image_name1) << name;
      EXPECT_EQ(read[k].image_name2, priors[k].image_name2) << name;
      EXPECT_LT(SignInvariantQuaternionDistance(read[k].cam2_from_cam1, priors[k].cam2_from_cam1), 1e-9) << name;
      if (format != PriorFormat::kOneDsfm) {
        EXPECT_NEAR(read[k].sigma_rad, priors[k].sigma_rad, 1e-9) << name;
      }
      if (format == PriorFormat::kGlomap || format == PriorFormat::kJson) {
        EXPECT_EQ(read[k].source, priors[k].source);
      }
    }
  }
}

TEST(PriorFormats, JsonHoldsNamesWithSpacesTheTextFormatsSaySo) {
  NamedRotationPrior prior = TiltPrior();
  prior.image_name1 = "left wing/IMG 0001.jpg";
  const auto read = ReadPriorFiles(PriorFormat::kJson, Reader(WritePriorFiles(PriorFormat::kJson, {prior}, 0.1)));
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].image_name1, prior.image_name1);
  for (const PriorFormat format : {PriorFormat::kGlomap, PriorFormat::kOneDsfm, PriorFormat::kG2o}) {
    testing::ExpectErrorMentions([&] { WritePriorFiles(format, {prior}, 0.1); },
                                 {"left wing/IMG 0001.jpg", "export as json"});
  }
}

// Reading `files` fails with a message that contains `expected`.
void ExpectReadError(PriorFormat format, const PriorFiles& files, const std::string& expected) {
  try {
    ReadPriorFiles(format, Reader(files));
    ADD_FAILURE() << "no error for " << expected;
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(expected), std::string::npos) << error.what();
  }
}

TEST(PriorFormats, BadInputNamesTheFileAndLine) {
  EXPECT_THROW(PriorFormatFromName("bal"), std::invalid_argument);
  NamedRotationPrior spaced = TiltPrior();
  spaced.image_name1 = "my image.png";
  EXPECT_THROW(WritePriorFiles(PriorFormat::kGlomap, {spaced}, 0.1), std::invalid_argument);

  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "# header\na.png b.png 1 0 0\n"}},
                  "relative_poses.txt:2");
  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "a.png b.png nan 0 0 0 0 0 0\n"}}, "not finite");
  ExpectReadError(PriorFormat::kOneDsfm, {{"list.txt", "a.png\n"}, {"EGs.txt", "0 5 1 0 0 0 1 0 0 0 1 0 0 0\n"}},
                  "image index 5");
  ExpectReadError(PriorFormat::kG2o, {{"names.txt", "a.png\nb.png\n"}}, "priors.g2o: cannot read");
  ExpectReadError(PriorFormat::kJson, {{"rotation_priors.json", "{\"priors\": [{\"image1\": \"a\"}]}"}},
                  "rotation_priors.json");
}

// prior_validation.h's one definition, in every reader and the writer: garbage is refused, not stored as a
// plausible rotation.
TEST(PriorFormats, InvalidPriorsAreRefusedByEveryReaderAndTheWriter) {
  const PriorFiles list = {{"list.txt", "a.png\nb.png\n"}};
  const auto one_dsfm = [&](const std::string& edge) {
    PriorFiles files = list;
    files["EGs.txt"] = edge;
    return files;
  };
  ExpectReadError(PriorFormat::kOneDsfm, one_dsfm("0 1 0 0 0 0 0 0 0 0 0 0 0 0\n"), "EGs.txt:1: rotation matrix");
  ExpectReadError(PriorFormat::kOneDsfm, one_dsfm("0 1 0 0 0 0 0 0 0 0 0 0 0 0\n"), "not orthonormal");
  ExpectReadError(PriorFormat::kOneDsfm, one_dsfm("0 1 1 0 0 0 1 0 0 0 -1 0 0 0\n"), "reflection");
  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "a.png b.png 1e308 1e308 1e308 1e308 0 0 0\n"}},
                  "overflows");
  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "a.png b.png 0 0 0 0 0 0 0\n"}}, "is zero");
  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "a.png b.png 1 0 0 0 0 0 0 5x\n"}},
                  "sigma '5x' is not a number");
  ExpectReadError(PriorFormat::kGlomap, {{"relative_poses.txt", "a.png b.png 1 0 0 0 0 0 0 -2\n"}},
                  "finite and positive");
  ExpectReadError(PriorFormat::kGlomap,
                  {{"relative_poses.txt", "a.png b.png 1 0 0 0 0 0 0\nb.png a.png 1 0 0 0 0 0 0\n"}},
                  "the pair a.png b.png has two priors (entries 1 and 2)");
  ExpectReadError(PriorFormat::kJson,
                  {{"rotation_priors.json",
                    "{\"priors\": [{\"image1\": \"a\", \"image2\": \"b\", \"qvec\": [1, 0, 0, 0], "
                    "\"sigma_deg\": 0}]}"}},
                  "rotation_priors.json:1: sigma");

  // Finite non-unit quaternions are normalised; a proper matrix printed with 6 digits is accepted.
  const std::vector<NamedRotationPrior> read =
      ReadPriorFiles(PriorFormat::kGlomap, Reader({{"relative_poses.txt", "a.png b.png 2 0 0 0 0 0 0\n"}}));
  ASSERT_EQ(read.size(), 1u);
  EXPECT_DOUBLE_EQ(read[0].cam2_from_cam1(0), 1.0);
  EXPECT_EQ(ReadPriorFiles(PriorFormat::kOneDsfm, Reader(one_dsfm("0 1 0.866025 -0.5 0 0.5 0.866025 0 0 0 1 0 0 0\n")))
                .size(),
            1u);

  NamedRotationPrior zero = TiltPrior();
  zero.cam2_from_cam1.setZero();
  NamedRotationPrior negative_sigma = TiltPrior();
  negative_sigma.sigma_rad = -0.1;
  for (const NamedRotationPrior& bad : {zero, negative_sigma}) {
    for (const PriorFormat format :
         {PriorFormat::kGlomap, PriorFormat::kOneDsfm, PriorFormat::kG2o, PriorFormat::kJson}) {
      EXPECT_THROW(WritePriorFiles(format, {bad}, 0.1), std::invalid_argument);
    }
  }
}

}  // namespace
}  // namespace colmapx
