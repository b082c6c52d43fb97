// The Manhattan frame of one image: the three orthogonal scene directions (walls, floor, door and window
// edges) that its line segments converge to, in camera coordinates. A segment and the camera centre span
// its interpretation plane; a segment is parallel to direction d when d lies in that plane (n . d = 0).
// RANSAC over pairs of segments (their planes meet in one direction; a third segment gives the second,
// orthogonal one), every segment weighted by its length so that a few long structural edges outvote many
// short texture lines, then a least-squares refinement on the inliers. An upright prior (on by default)
// keeps only frames with one direction near the image's vertical, as photos and sequences mostly are.
//
// A frame is known only up to the 24 rotations of a cube (which direction is "x", and its sign):
// `cam_from_frame` and `cam_from_frame * S` for S in CubeRotations() are the same frame.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace colmapx {

struct LineSegmentPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit normal of the interpretation plane (camera axes)
  double length_px = 0.0;                             // the segment's length in the image
};

struct ManhattanFrameOptions {
  // A segment belongs to a direction when that direction is within 2 x endpoint error / length (radians)
  // of its plane, at most this angle; its support falls off quadratically within that tolerance.
  double inlier_angle_deg = 3.0;
  double endpoint_error_px = 1.0;
  int num_hypotheses = 4000;
  // The upright prior: one direction within this angle of the camera's y axis; 90 turns it off.
  double max_vertical_tilt_deg = 30.0;
  // A frame needs this many inlier segments on at least two of its directions ...
  int min_segments_per_direction = 6;
  // ... and at least this share of the total segment length.
  double min_inlier_length_fraction = 0.25;
  unsigned int seed = 1;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct ManhattanFrameEstimate {
  bool found = false;
  std::string failure;  // why no frame was found
  // Columns: the three directions in camera coordinates (a rotation; see the cube symmetry above).
  Eigen::Matrix3d cam_from_frame = Eigen::Matrix3d::Identity();
  std::array<int, 3> num_segments{{0, 0, 0}};  // inlier segments per direction
  double inlier_length_fraction = 0.0;         // of all segments' length
  int num_input_segments = 0;
  // The segments it was estimated from, kept so that a group of images can pool them
  // (priors/manhattan_bridge_candidates.h).
  std::vector<LineSegmentPlane> segments;
};

ManhattanFrameEstimate EstimateManhattanFrame(const std::vector<LineSegmentPlane>& segments,
                                              const ManhattanFrameOptions& options);

// Gauss-Newton from `frame` on the squared distances n . d of the segments within tolerance of one of its
// directions, each weighted by its length over its squared tolerance.
Eigen::Matrix3d RefineManhattanFrame(const std::vector<LineSegmentPlane>& segments,
                                     const ManhattanFrameOptions& options, const Eigen::Matrix3d& frame);

// The 24 proper rotations that map the coordinate axes onto themselves (signed permutation matrices with
// determinant +1); [0] is the identity.
const std::array<Eigen::Matrix3d, 24>& CubeRotations();

// Of the 24 equivalent forms frame * S, the one nearest to `reference`.
Eigen::Matrix3d NearestEquivalentFrame(const Eigen::Matrix3d& reference, const Eigen::Matrix3d& frame);

// The angle between two frames up to the cube symmetry, degrees (at most about 62.8).
double ManhattanFrameDistanceDeg(const Eigen::Matrix3d& frame_a, const Eigen::Matrix3d& frame_b);

}  // namespace colmapx
