// Name-order ranks, as sequential captures number their frames.
#include <gtest/gtest.h>

#include "common/name_order.h"

namespace colmapx {
namespace {

TEST(NameOrder, RanksFollowTheSortedNamesNotTheIds) {
  const std::unordered_map<ImageId, int> rank =
      NameOrderRanks({{7, "frame_003.png"}, {2, "frame_010.png"}, {5, "frame_001.png"}});
  EXPECT_EQ(rank.at(5), 0);
  EXPECT_EQ(rank.at(7), 1);
  EXPECT_EQ(rank.at(2), 2);
}

}  // namespace
}  // namespace colmapx
