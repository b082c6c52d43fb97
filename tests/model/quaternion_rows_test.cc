#include "model/quaternion_rows.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace colmapx {
namespace {

TEST(QuaternionRows, EveryRowOfAFloatTensorIsItsWxyzQuaternionAsStored) {
  const torch::Tensor rows = torch::tensor({1.0f, 0.0f, 0.0f, 0.0f, 0.5f, -0.5f, 0.25f, 2.0f}).view({2, 4});
  const std::vector<QuaternionWxyz> quaternions = QuaternionsOfRows(rows);
  ASSERT_EQ(quaternions.size(), 2u);
  EXPECT_EQ(quaternions[0], QuaternionWxyz(1, 0, 0, 0));
  EXPECT_EQ(quaternions[1], QuaternionWxyz(0.5, -0.5, 0.25, 2.0));  // not normalized
  EXPECT_EQ(QuaternionOfRow(rows, 1), quaternions[1]);
  EXPECT_EQ(QuaternionOfRow(rows.to(torch::kBFloat16), 1), quaternions[1]);  // exact in bf16 too
  EXPECT_EQ(QuaternionOfRow(rows.t().contiguous().t(), 1), quaternions[1]);  // strides do not matter
}

TEST(QuaternionRows, ATensorThatIsNotOneQuaternionARowOrARowOutsideItIsRefused) {
  EXPECT_THROW(QuaternionsOfRows(torch::zeros({4})), std::invalid_argument);
  EXPECT_THROW(QuaternionsOfRows(torch::zeros({2, 3})), std::invalid_argument);
  EXPECT_THROW(QuaternionOfRow(torch::zeros({2, 4}), 2), std::invalid_argument);
  EXPECT_THROW(QuaternionOfRow(torch::zeros({2, 4}), -1), std::invalid_argument);
  EXPECT_TRUE(QuaternionsOfRows(torch::zeros({0, 4})).empty());
}

}  // namespace
}  // namespace colmapx
