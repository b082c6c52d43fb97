#include "priors/bridge_vote_reliability.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "common/number_format.h"
#include "common/option_checks.h"

namespace colmapx {
namespace {

struct Tally {
  int votes = 0;
  double probability_sum = 0.0;
  int right = 0;

  void Add(double probability, bool is_right) {
    ++votes;
    probability_sum += probability;
    right += is_right ? 1 : 0;
  }
  VoteReliabilityRow Row(const std::string& label) const {
    return {label, votes, votes > 0 ? probability_sum / votes : 0.0,
            votes > 0 ? static_cast<double>(right) / votes : 0.0};
  }
};

std::string ProbabilityBinLabel(size_t bin, double min_probability) {
  const std::string rule = FixedDecimals(min_probability, 3);
  switch (bin) {
    case 0:
      return "p < 0.9";
    case 1:
      return "0.9 <= p < 0.99";
    case 2:
      return "0.99 <= p < " + rule;
    default:
      return "p >= " + rule + " (decisive)";
  }
}

size_t ProbabilityBin(double probability, double min_probability) {
  if (probability >= min_probability) return 3;
  if (probability >= 0.99) return 2;
  return probability >= 0.9 ? 1 : 0;
}

}  // namespace

std::vector<Eigen::Matrix3d> QuarterTurnsAbout(const Eigen::Vector3d& up) {
  std::vector<Eigen::Matrix3d> turns;
  for (int k = 0; k < 4; ++k) turns.push_back(Eigen::AngleAxisd(k * M_PI / 2.0, up.normalized()).toRotationMatrix());
  return turns;
}

void VoteReliabilityOptions::Check() const {
  if (candidates.size() < 2) throw std::invalid_argument("a simulated vote needs at least two candidates");
  CheckOptionPositive("candidate_sigma_deg", candidate_sigma_deg);
  CheckOptionInRange("max_pairs", max_pairs, 1, kMaxSimulatedBridgePairs);
  vote.Check();
}

VoteReliability MeasureVoteReliability(const std::vector<SimulatedBridgeScene>& scenes,
                                       const VoteReliabilityOptions& options) {
  options.Check();
  VoteReliability reliability;
  reliability.no_overlap_prior_weight = options.vote.no_overlap_prior_weight;
  std::vector<Tally> by_probability(4), by_pairs(options.max_pairs);
  double loss_sum = 0.0;
  for (const SimulatedBridgeScene& scene : scenes) {
    const int m = static_cast<int>(scene.pairs.size());
    if (m > kMaxSimulatedBridgePairs) {
      throw std::invalid_argument("scene " + scene.name + ": " + std::to_string(m) + " pairs (at most " +
                                  std::to_string(kMaxSimulatedBridgePairs) + ")");
    }
    for (unsigned subset = 1; subset < (1u << m); ++subset) {
      const int size = __builtin_popcount(subset);
      if (size > options.max_pairs) continue;
      std::vector<CrossPairRotation> pairs;
      for (int k = 0; k < m; ++k) {
        if (!(subset & (1u << k))) continue;
        CrossPairRotation pair = scene.pairs[k];
        pair.image_a = static_cast<ImageId>(2 * k + 1);  // every pair its own two images
        pair.image_b = static_cast<ImageId>(2 * k + 2);
        pairs.push_back(pair);
      }
      const CandidateVote vote =
          VoteOnBridgeCandidates(options.candidates, options.candidate_sigma_deg, pairs, options.vote);
      const double probability = vote.probability[vote.winner];
      const bool right = vote.winner == 0;
      ++reliability.num_votes;
      loss_sum -= std::log(std::max(vote.probability[0], 1e-300));
      by_probability[ProbabilityBin(probability, options.vote.min_probability)].Add(probability, right);
      by_pairs[size - 1].Add(probability, right);
      if (vote.decisive) {
        ++reliability.num_decisive;
        reliability.num_decisive_wrong += right ? 0 : 1;
      }
    }
  }
  if (reliability.num_votes == 0) throw std::invalid_argument("no simulated bridge: no scene has a pair");
  reliability.log_loss = loss_sum / reliability.num_votes;
  for (size_t bin = 0; bin < by_probability.size(); ++bin) {
    reliability.by_probability.push_back(
        by_probability[bin].Row(ProbabilityBinLabel(bin, options.vote.min_probability)));
  }
  for (size_t size = 0; size < by_pairs.size(); ++size) {
    reliability.by_pairs.push_back(by_pairs[size].Row(std::to_string(size + 1) + (size == 0 ? " pair" : " pairs")));
  }
  return reliability;
}

std::string VoteReliabilityMarkdown(const std::vector<VoteReliability>& reliabilities) {
  std::ostringstream md;
  md << "| votes |";
  for (const VoteReliability& r : reliabilities)
    md << " weight " << FixedDecimals(r.no_overlap_prior_weight, 2) << " |";
  md << "\n|---|";
  for (size_t k = 0; k < reliabilities.size(); ++k) md << "---|";
  md << "\n";
  const auto cell = [](const VoteReliabilityRow& row) {
    if (row.votes == 0) return std::string("—");
    return std::to_string(row.votes) + ": p " + FixedDecimals(row.mean_probability, 3) + ", right " +
           FixedDecimals(row.right_fraction, 3);
  };
  const auto rows = [&](const std::vector<VoteReliabilityRow> VoteReliability::*member) {
    for (size_t i = 0; i < (reliabilities.front().*member).size(); ++i) {
      md << "| " << (reliabilities.front().*member)[i].label << " |";
      for (const VoteReliability& r : reliabilities) md << " " << cell((r.*member)[i]) << " |";
      md << "\n";
    }
  };
  rows(&VoteReliability::by_probability);
  rows(&VoteReliability::by_pairs);
  md << "| **decisive and wrong** |";
  for (const VoteReliability& r : reliabilities) {
    md << " **" << r.num_decisive_wrong << " of " << r.num_decisive << "** |";
  }
  md << "\n| log loss (mean -log p of the truth) |";
  for (const VoteReliability& r : reliabilities) md << " " << FixedDecimals(r.log_loss, 3) << " |";
  md << "\n";
  return md.str();
}

}  // namespace colmapx
