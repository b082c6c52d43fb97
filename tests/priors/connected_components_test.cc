// Connected components: grouping, ordering and unknown nodes.
#include <gtest/gtest.h>

#include "priors/connected_components.h"

namespace colmapx {
namespace {

TEST(ConnectedComponents, GroupsAndOrdersComponents) {
  const ConnectedComponents result = FindConnectedComponents({1, 2, 3, 4, 5, 6}, {{1, 2}, {5, 4}, {6, 5}});
  ASSERT_EQ(result.components.size(), 3u);
  EXPECT_EQ(result.components[0], (std::vector<ImageId>{4, 5, 6}));
  EXPECT_EQ(result.components[1], (std::vector<ImageId>{1, 2}));
  EXPECT_EQ(result.components[2], (std::vector<ImageId>{3}));
  EXPECT_EQ(result.component_of.at(6), 0);
  EXPECT_THROW(FindConnectedComponents({1}, {{1, 9}}), std::invalid_argument);
}

}  // namespace
}  // namespace colmapx
