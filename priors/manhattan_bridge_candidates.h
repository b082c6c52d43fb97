// Manhattan-frame candidates for the rotation across a bridge. The frames of a rigid camera group's
// images, carried into the group's coordinates by its own rotations, agree up to the cube symmetry: they
// combine into one frame per group with its spread. Two groups' frames then leave 24 candidates for the
// rotation between the groups, 4 when both groups know which direction is up (a turn about the vertical);
// the image pairs across the bridge only have to choose among them, each voting with its own sigma.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "priors/bridge_rotation_consensus.h"
#include "priors/manhattan_frame.h"
#include "priors/relative_rotation_edge.h"

namespace colmapx {

struct GroupImageFrame {
  ImageId image_id = 0;
  Eigen::Matrix3d cam_from_group = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d cam_from_frame = Eigen::Matrix3d::Identity();  // the image's Manhattan frame
};

struct GroupManhattanFrameOptions {
  // An image's frame agrees with the group's when within this angle (up to the cube symmetry).
  double agreement_deg = 5.0;
  // The group has a frame when at least this many images agree on it ...
  int min_agreeing_images = 2;
  // ... and they are at least this share of the images with a frame.
  double min_agreeing_fraction = 0.5;
  // The smallest sigma (per axis) a group frame is given, whatever its spread: the group frames of the
  // rendered scenes are 1.1-1.9 deg from the truth (plugin/README.md).
  double min_sigma_deg = 1.0;
  // Up is the frame direction nearest to the images' mean up vector, when within this angle of it.
  double max_up_angle_deg = 30.0;

  void Check() const;
};

struct GroupManhattanFrame {
  bool found = false;
  std::string failure;
  Eigen::Matrix3d group_from_frame = Eigen::Matrix3d::Identity();
  int num_images = 0;  // images with a frame of their own
  int num_agreeing = 0;
  std::vector<ImageId> agreeing_images;
  double median_deviation_deg = 0.0;  // of the agreeing images' frames from the group's
  double sigma_deg = 0.0;             // per axis, of the group frame
  bool has_up = false;
  Eigen::Vector3d up = Eigen::Vector3d::Zero();  // the frame direction that is up, group coordinates
  bool from_pooled_segments = false;  // EstimatePooledGroupManhattanFrame, not the images' own frames
};

GroupManhattanFrame CombineGroupManhattanFrames(const std::vector<GroupImageFrame>& images,
                                                const GroupManhattanFrameOptions& options);

struct GroupImageSegments {
  ImageId image_id = 0;
  Eigen::Matrix3d cam_from_group = Eigen::Matrix3d::Identity();
  const std::vector<LineSegmentPlane>* segments = nullptr;  // camera coordinates
  bool has_frame = false;                                     // a frame of its own ...
  Eigen::Matrix3d cam_from_frame = Eigen::Matrix3d::Identity();  // ... and which
};

// One frame from the segments of all the group's images at once, for a group whose images do not agree
// on one (each sees too little structure: a frontal wall, strong texture). A segment's direction depends
// only on its plane's normal, not on where the camera is, so the images' normals carried into group
// coordinates are one set of segments; the upright prior is about the images' mean up. Sigma per axis is
// the jackknife's over the images (each left out in turn, the frame refined without its segments);
// `num_agreeing` counts the images whose own frame lies within `agreement_deg` of the pooled one.
GroupManhattanFrame EstimatePooledGroupManhattanFrame(const std::vector<GroupImageSegments>& images,
                                                      const ManhattanFrameOptions& frame_options,
                                                      const GroupManhattanFrameOptions& options);

// The group's frame: the consensus of its images' own frames, or, where they do not agree, the frame of
// their pooled segments (the failure names both reasons when neither is found).
GroupManhattanFrame EstimateGroupManhattanFrame(const std::vector<GroupImageSegments>& images,
                                                const ManhattanFrameOptions& frame_options,
                                                const GroupManhattanFrameOptions& options);

// The rotations b_from_a that map frame A onto frame B: 24, or the 4 that also map up onto up.
std::vector<Eigen::Matrix3d> ManhattanBridgeCandidates(const GroupManhattanFrame& frame_a,
                                                       const GroupManhattanFrame& frame_b);

struct CandidateVoteOptions {
  // Each pair's vote is a mixture: with this probability it says nothing (a wrong prior, a bad geometry),
  // so that no pair counts more than log(1 / this) against a candidate.
  double outlier_probability = 0.01;
  // A candidate is chosen when its posterior probability reaches this: odds of 999 : 1 against all others
  // together. Priors of sigma 5 deg choose with 3 images a side; priors of sigma 40 deg that lie 30 deg from
  // one candidate and 60 from the next do not choose with up to 8.
  double min_probability = 0.999;
  // The weight of a network prior that claims no overlap (its rotation turns by more than 90 deg): 44 % of
  // such priors of the campaign's stage 12 -> 15 lie nearer a wrong quarter turn, and at weight 1 one in 13
  // of the votes of its validation scenes' no-overlap pairs that reach the rule chose a wrong candidate
  // (bridge_vote_calibrator, plugin/README.md). The largest weight at which none did, for it and for the
  // pairs shipped after it (ship_weights.sh checks every pair it ships).
  double no_overlap_prior_weight = 0.3;
  // ... and of one that claims small overlap (45-90 deg): the campaign's stage 20 (routed to stage 15) put
  // four such priors of one validation panorama's no-overlap pairs on one wrong quarter turn (sigma 7-12
  // deg), decisive at weight 1 whatever the weight above; at 0.8 no decisive vote was wrong.
  double small_overlap_prior_weight = 0.8;

  void Check() const;
};

struct CandidateVote {
  std::vector<Eigen::Matrix3d> candidates;
  std::vector<double> log_likelihood;  // per candidate, pairs counted as independent images (below)
  std::vector<double> probability;     // posterior, uniform prior over the candidates
  std::vector<int> votes;              // pairs nearest to each candidate
  int winner = -1;
  int runner_up = -1;
  double candidate_sigma_deg = 0.0;  // per axis: the two group frames' sigmas combined
  double num_independent = 0.0;      // distinct images on the thinner side
  bool decisive = false;             // the winner's probability reaches min_probability
};

// Pairs sharing an image share its errors: their log-likelihoods are scaled by the number of distinct
// images on the thinner side over the number of pairs, and those of network priors that claim no or small
// overlap by options.no_overlap_prior_weight and options.small_overlap_prior_weight.
CandidateVote VoteOnBridgeCandidates(const std::vector<Eigen::Matrix3d>& candidates, double candidate_sigma_deg,
                                     const std::vector<CrossPairRotation>& pairs, const CandidateVoteOptions& options);

}  // namespace colmapx
