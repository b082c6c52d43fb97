// prior_pair_selector through the colmap-extended binary on a small database with two models, weak
// verified pairs and raw-match noise between them, and an unregistered image.
#include <fstream>

#include <gtest/gtest.h>

#include "base/database.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

TEST(PriorPairSelector, RanksByNameOrderAndWeakVerifiedPairsUnderCaps) {
  const auto folder = testing::ScratchFolder("PriorPairSelector");
  const std::string database_path = (folder / "database.db").string();
  testing::MakeDatabaseWithImages(
      database_path, {"a1.png", "a2.png", "a3.png", "a4.png", "b1.png", "b2.png", "b3.png", "b4.png", "u1.png"});
  {
    colmap::Database database(database_path);
    const auto write_inliers = [&](colmap::image_t a, colmap::image_t b, int n) {
      colmap::TwoViewGeometry geometry;
      geometry.config = colmap::TwoViewGeometry::CALIBRATED;
      for (int k = 0; k < n; ++k) geometry.inlier_matches.emplace_back(k, k);
      database.WriteTwoViewGeometry(a, b, geometry);
    };
    write_inliers(4, 5, 8);        // a4 - b1: too few for the mapper, still a signal
    write_inliers(7, 2, 3);        // a2 - b3, written in the swapped order
    write_inliers(1, 2, 500);      // inside model A: never a candidate
    colmap::FeatureMatches noise;  // raw matches alone are no signal
    for (int k = 0; k < 40; ++k) noise.emplace_back(k, k);
    database.WriteMatches(3, 8, noise);  // a3 - b4
  }
  testing::WriteTextModelWithoutPoints(folder / "sparse" / "0",
                                       {{1, "a1.png"}, {2, "a2.png"}, {3, "a3.png"}, {4, "a4.png"}});
  testing::WriteTextModelWithoutPoints(folder / "sparse" / "1",
                                       {{5, "b1.png"}, {6, "b2.png"}, {7, "b3.png"}, {8, "b4.png"}});

  const auto pairs_path = folder / "pairs.txt";
  const auto run =
      testing::RunCommand(testing::ColmapExtended() + " prior_pair_selector --database_path " + database_path +
                          " --input_path " + (folder / "sparse").string() + " --output_path " + pairs_path.string() +
                          " --PriorPairs.max_pairs_per_component_pair 3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // A-B: a4-b1 (adjacent, 8 inliers), a2-b3 (3 inliers), then the nearest in name order (a3-b1 before
  // a4-b2 on ids). u1, unregistered: its three nearest neighbours in name order.
  EXPECT_EQ(testing::ReadDataLines(pairs_path),
            (std::vector<std::string>{"a4.png b1.png", "a2.png b3.png", "b4.png u1.png", "a3.png b1.png",
                                      "b3.png u1.png", "b2.png u1.png"}));
}

}  // namespace
}  // namespace colmapx
