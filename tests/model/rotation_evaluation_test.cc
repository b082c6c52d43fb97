// The evaluator's table against a hand-computed example.
#include <filesystem>

#include <gtest/gtest.h>

#include "model/rotation_evaluation.h"

namespace colmapx {
namespace {

TEST(RotationEvaluation, TableMatchesAHandComputedExample) {
  const std::vector<EvaluatedPair> pairs = {{OverlapClass::kLarge, true, 1.0, {1.0, 0.5}},
                                            {OverlapClass::kLarge, true, 3.0, {2.0, 2.5}},
                                            {OverlapClass::kLarge, true, 20.0, {19.0, 3.0}},
                                            {OverlapClass::kNone, true, 100.0, {99.0, 4.0}},
                                            {OverlapClass::kNone, false, 0.0, {170.0, 90.0}}};
  const std::vector<ErrorTableRow> rows = SummarizeErrors("m", pairs);
  ASSERT_EQ(rows.size(), 3u);  // Large, None, all (no Small pairs)
  EXPECT_EQ(rows[0].overlap, "Large");
  EXPECT_DOUBLE_EQ(rows[0].mean_deg, 8.0);
  EXPECT_DOUBLE_EQ(rows[0].median_deg, 3.0);
  EXPECT_NEAR(rows[0].percent_within_10_deg, 200.0 / 3.0, 1e-12);
  EXPECT_GE(rows[0].percent_within_30_deg, rows[0].percent_within_10_deg);
  EXPECT_EQ(rows[1].num_pairs, 2);
  EXPECT_EQ(rows[1].num_estimated, 1);
  EXPECT_DOUBLE_EQ(rows[1].median_deg, 100.0);
  EXPECT_DOUBLE_EQ(rows[1].median_yaw_error_deg, 99.0);  // the pair without an estimate left out
  EXPECT_DOUBLE_EQ(rows[1].median_tilt_error_deg, 4.0);
  EXPECT_EQ(rows[2].overlap, "all");
  EXPECT_DOUBLE_EQ(rows[2].median_deg, 11.5);  // 1, 3, 20, 100
  EXPECT_DOUBLE_EQ(rows[2].mean_deg, 31.0);
  EXPECT_DOUBLE_EQ(rows[2].percent_within_10_deg, 50.0);
  EXPECT_NE(ErrorTableMarkdown(rows).find("| m | all | 5 | 80.0% | 31.00 | 11.50 | 50.0 |"), std::string::npos)
      << ErrorTableMarkdown(rows);
  EXPECT_NE(YawTiltTableMarkdown(rows).find("| m | Large | 3.00 | 2.00 | 2.50 |"), std::string::npos)
      << YawTiltTableMarkdown(rows);
}

}  // namespace
}  // namespace colmapx
