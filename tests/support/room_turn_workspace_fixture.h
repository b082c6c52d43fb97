// Base fixture of the tests on the room_turn workspace that the reconstruction test leaves behind: each
// test gets its own copy of the database, the ground truth, and the bridge pairs across the turn.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "base/reconstruction.h"
#include "tests/support/ground_truth_priors.h"
#include "tests/support/test_support.h"

namespace colmapx::testing {

class RoomTurnWorkspaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = SceneFolder("room_turn");
    ground_truth_.ReadText((scene_ / "ground_truth").string());
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    folder_ = ScratchFolder(std::string(info->test_suite_name()) + "_" + info->name());
    database_ = (folder_ / "database.db").string();
    ASSERT_TRUE(std::filesystem::exists(RoomTurnWorkspace() / "database.db")) << "run the room_turn fixture first";
    std::filesystem::copy_file(RoomTurnWorkspace() / "database.db", database_);
  }

  // The last frames of group A and the first of group B: 120 deg apart, no overlap.
  static std::vector<std::pair<std::string, std::string>> BridgePairs() {
    std::vector<std::pair<std::string, std::string>> pairs;
    for (const char* a : {"010_A.png", "011_A.png", "012_A.png"})
      for (const char* b : {"013_B.png", "014_B.png", "015_B.png"}) pairs.emplace_back(a, b);
    return pairs;
  }

  // Test-only priors on the bridge pairs: ground truth with 5 deg noise per axis, sigma 5 deg.
  void WriteBridgePriors() {
    WriteGroundTruthPriors(database_, ground_truth_, BridgePairs(), GroundTruthPriorOptions());
  }

  std::filesystem::path SparseModels() const { return RoomTurnWorkspace() / "sparse"; }

  std::filesystem::path scene_, folder_;
  std::string database_;
  colmap::Reconstruction ground_truth_;
};

}  // namespace colmapx::testing
