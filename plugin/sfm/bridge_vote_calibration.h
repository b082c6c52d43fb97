// The bridge_vote_calibrator command's job: how honest the Manhattan-candidate vote's probability is for a
// network's priors, on simulated bridges (priors/bridge_vote_reliability.h) made from the network's
// predictions on a manifest's pairs (rotation_model_evaluator's predictions.csv): the pairs of one panorama
// are one scene, every subset of them up to --max_pairs one bridge. As in the view graph of a bridge that
// matching did not join, a prior that claims overlap matching would verify (optical axes less than half
// the field of view apart) is left out (ViewGraphOptions::drop_contradicted_priors). Measured at each weight to try for
// network priors that claim no overlap; the largest weight at which no decisive vote is wrong is the one
// the bridger should use (--Bridging.no_overlap_prior_weight). Use validation pairs.
#pragma once

#include <string>
#include <vector>

#include "model/rotation_network_config.h"
#include "priors/bridge_vote_reliability.h"

namespace colmapx {

struct BridgeVoteCalibrationOptions {
  std::string classes = "None";  // the overlap classes (by the truth) of the pairs that vote, comma-separated
  int max_pairs = 5;
  double candidate_sigma_deg = 2.0;
  double crop_fov_deg = kNetworkFovDeg;                      // the manifest's crops'
  std::string weights_to_try = "1,0.7,0.5,0.4,0.3,0.2,0.1";  // the bridger's default is added if missing
  CandidateVoteOptions vote;
  // Fail (after printing) when a decisive vote is wrong at the bridger's default weight: for scripts
  // that must not ship such weights.
  bool require_safe_default = false;

  // Throws std::invalid_argument naming the first bad value.
  void Check() const;
};

struct BridgeVoteCalibration {
  std::string method;  // the predictions' method (one network)
  int num_scenes = 0;
  int num_pairs = 0;
  int num_left_out = 0;                        // priors that claim overlap matching would verify
  std::vector<VoteReliability> reliabilities;  // per weight tried, in the order given
  double largest_safe_weight = -1.0;           // -1: every weight tried gave a decisive wrong vote
  size_t default_index = 0;                    // of the bridger's default weight in `reliabilities`
  std::string markdown;
};

// Throws std::runtime_error naming the file for a bad manifest or predictions, or predictions that are not
// of exactly one method covering the manifest's pairs of the classes.
BridgeVoteCalibration CalibrateBridgeVote(const std::string& manifest_path, const std::string& predictions_path,
                                          const BridgeVoteCalibrationOptions& options);

}  // namespace colmapx
