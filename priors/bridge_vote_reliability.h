// How often the Manhattan-candidate vote (manhattan_bridge_candidates.h) picks the right candidate, against
// the probability it claims, on simulated bridges whose truth is known: the rotation priors of image pairs
// of one scene, each pair's estimate carried into the scene's world frame (where the truth is the
// identity), and every subset of them up to a size voting among the quarter turns about the world's up.
// The pairs of one scene share its errors (one room, one network), as the pairs across a real bridge do.
// It measures CandidateVoteOptions::no_overlap_prior_weight and small_overlap_prior_weight: the weights of
// network priors at which a vote that reaches the rule is right.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "priors/bridge_rotation_consensus.h"
#include "priors/manhattan_bridge_candidates.h"

namespace colmapx {

// The pairs of one scene, each b_from_a in the scene's world frame: the truth is the identity.
struct SimulatedBridgeScene {
  std::string name;
  std::vector<CrossPairRotation> pairs;  // each with images of its own
};

// The rotations by 0, 90, 180 and 270 deg about `up` (the first is the truth of a simulated bridge).
std::vector<Eigen::Matrix3d> QuarterTurnsAbout(const Eigen::Vector3d& up);

// The most pairs a scene may have (every subset of them votes) and the largest bridge simulated.
inline constexpr int kMaxSimulatedBridgePairs = 20;

struct VoteReliabilityOptions {
  std::vector<Eigen::Matrix3d> candidates;  // [0]: the truth
  double candidate_sigma_deg = 2.0;         // the two group frames' sigmas combined (bridge_decisions.cc)
  int max_pairs = 5;                        // every subset of a scene's pairs up to this size votes
  CandidateVoteOptions vote;

  void Check() const;
};

struct VoteReliabilityRow {
  std::string label;
  int votes = 0;
  double mean_probability = 0.0;  // of the winner
  double right_fraction = 0.0;    // votes whose winner is the truth
};

struct VoteReliability {
  double no_overlap_prior_weight = 1.0;
  int num_votes = 0;
  double log_loss = 0.0;  // mean -log p(truth)
  int num_decisive = 0;   // the winner's p reaches vote.min_probability
  int num_decisive_wrong = 0;
  std::vector<VoteReliabilityRow> by_probability;  // bins of the winner's p
  std::vector<VoteReliabilityRow> by_pairs;        // per subset size
};

// Every subset's vote, with the options' vote settings.
VoteReliability MeasureVoteReliability(const std::vector<SimulatedBridgeScene>& scenes,
                                       const VoteReliabilityOptions& options);

// Markdown: the reliabilities side by side, by the winner's probability and by subset size.
std::string VoteReliabilityMarkdown(const std::vector<VoteReliability>& reliabilities);

}  // namespace colmapx
