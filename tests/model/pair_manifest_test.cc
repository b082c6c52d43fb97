// The pair manifest: round trip, and malformed rows named by file and line.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "common/units.h"
#include "model/pair_manifest.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

namespace fs = std::filesystem;
using testing::ExpectErrorMentions;
using testing::ScratchFolder;

TEST(PairManifest, RoundTripsAndRejectsMalformedRows) {
  const fs::path folder = ScratchFolder("pair_manifest");
  PairRecord pair;
  pair.pair_id = "Small_3";
  pair.panorama_id = pair.panorama_id2 = "pano";
  pair.image1 = "images/a.png";
  pair.image2 = "images/b.png";
  pair.view1 = {10, 5};
  pair.view2 = {80, -5};
  pair.cam2_from_cam1 = QuaternionFromRotationMatrix(RotationMatrixFromAngleAxis(Eigen::Vector3d(0, DegToRad(70), 0)));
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

}  // namespace
}  // namespace colmapx
