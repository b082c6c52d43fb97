// Manhattan frames on the rendered scenes, against their ground truth: the room's walls are the world
// axes, so every image's true frame is its ground-truth rotation (up to the cube symmetry). Per image
// (line segments at full resolution), per group of frames (A before the turn, B after, ...; the group's
// rotations are the ground truth's, as a sparse model's are up to its own gauge), and per pair of groups
// (do the 4 or 24 candidates hold the true rotation between them, which here is the identity?). Prints one
// table row per scene, the rows of plugin/README.md: images, images without a frame, per-image error median /
// 90th percentile / max, groups with a frame, the worst group frame error, candidates per bridge, the worst
// distance from the truth to the nearest candidate, and the groups whose frame comes from their pooled
// segments (their images' own frames do not agree on one).
#include <iomanip>
#include <iostream>
#include <map>

#include <gtest/gtest.h>

#include "base/reconstruction.h"
#include "common/rotation_conventions.h"
#include "common/statistics.h"
#include "plugin/sfm/image_manhattan_frames.h"
#include "priors/manhattan_bridge_candidates.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

// The group letter of a scene's image name ("013_B.png" -> 'B').
char GroupOf(const std::string& name) { return name.at(name.find('_') + 1); }

class ManhattanFramesOnScene : public ::testing::TestWithParam<std::string> {};

TEST_P(ManhattanFramesOnScene, ImageAndGroupFramesAndBridgeCandidatesMatchTheGroundTruth) {
  const std::filesystem::path scene = testing::SceneFolder(GetParam());
  colmap::Reconstruction truth;
  truth.Read((scene / "ground_truth").string());

  std::vector<ImageToAnalyze> images;
  for (const colmap::image_t id : truth.RegImageIds()) {
    const colmap::Image& image = truth.Image(id);
    images.push_back({id, (scene / "images" / image.Name()).string(), truth.Camera(image.CameraId())});
  }
  const auto estimates = EstimateImageManhattanFrames(images, ImageManhattanFrameOptions());

  std::vector<double> image_errors;
  std::map<char, std::vector<GroupImageSegments>> groups;
  int num_failed = 0;
  for (const auto& [id, estimate] : estimates) {
    const colmap::Image& image = truth.Image(id);
    groups[GroupOf(image.Name())].push_back(
        {id, image.RotationMatrix(), &estimate.segments, estimate.found, estimate.cam_from_frame});
    if (!estimate.found) {
      ++num_failed;
      continue;
    }
    image_errors.push_back(ManhattanFrameDistanceDeg(image.RotationMatrix(), estimate.cam_from_frame));
  }
  for (auto& [letter, members] : groups) {
    std::sort(members.begin(), members.end(),
              [](const GroupImageSegments& a, const GroupImageSegments& b) { return a.image_id < b.image_id; });
  }
  ASSERT_FALSE(image_errors.empty());
  std::sort(image_errors.begin(), image_errors.end());
  const double median = Median(image_errors);
  const double p90 = image_errors[static_cast<size_t>(0.9 * (image_errors.size() - 1))];

  std::map<char, GroupManhattanFrame> group_frames;
  double worst_group_error = 0.0;
  std::string groups_from_pooled_segments;
  for (const auto& [letter, members] : groups) {
    const GroupManhattanFrame frame =
        EstimateGroupManhattanFrame(members, ManhattanFrameOptions(), GroupManhattanFrameOptions());
    ASSERT_TRUE(frame.found) << GetParam() << " group " << letter << ": " << frame.failure;
    if (frame.from_pooled_segments) {
      groups_from_pooled_segments += std::string(groups_from_pooled_segments.empty() ? "" : ", ") + letter + " (" +
                                     std::to_string(frame.num_agreeing) + " of " + std::to_string(members.size()) +
                                     " images' own frames agree)";
    }
    EXPECT_TRUE(frame.has_up) << GetParam() << " group " << letter;
    const double error = ManhattanFrameDistanceDeg(Eigen::Matrix3d::Identity(), frame.group_from_frame);
    EXPECT_LE(error, 2.0) << GetParam() << " group " << letter;
    worst_group_error = std::max(worst_group_error, error);
    group_frames[letter] = frame;
  }
  double worst_containment = 0.0;
  size_t num_candidates = 0;
  for (const auto& [a, frame_a] : group_frames) {
    for (const auto& [b, frame_b] : group_frames) {
      if (a >= b) continue;
      double nearest = 180.0;
      const std::vector<Eigen::Matrix3d> candidates = ManhattanBridgeCandidates(frame_a, frame_b);
      num_candidates = std::max(num_candidates, candidates.size());
      for (const Eigen::Matrix3d& candidate : candidates) {
        nearest = std::min(nearest, RotationAngleDeg(candidate));
      }
      EXPECT_LE(nearest, 2.0) << GetParam() << " groups " << a << " and " << b;
      worst_containment = std::max(worst_containment, nearest);
    }
  }
  EXPECT_LE(median, 2.0);
  if (group_frames.size() > 1) EXPECT_EQ(num_candidates, 4u);
  std::cout << std::fixed << std::setprecision(2) << "| " << GetParam() << " | " << estimates.size() << " | "
            << num_failed << " | " << median << " | " << p90 << " | " << image_errors.back() << " | "
            << group_frames.size() << " | " << worst_group_error << " | " << num_candidates << " | "
            << worst_containment << " | " << (groups_from_pooled_segments.empty() ? "-" : groups_from_pooled_segments) << " |"
            << std::endl;
}

INSTANTIATE_TEST_SUITE_P(Scenes, ManhattanFramesOnScene,
                         ::testing::Values("room_turn", "room_turn_90", "room_uturn", "room_turn_with_frames",
                                           "tripod"));

}  // namespace
}  // namespace colmapx
