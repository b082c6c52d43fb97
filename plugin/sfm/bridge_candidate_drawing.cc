#include "plugin/sfm/bridge_candidate_drawing.h"

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "common/number_format.h"
#include "common/rotation_conventions.h"
#include "common/units.h"

namespace colmapx {
namespace {

constexpr int kPanelWidth = 560, kPanelHeight = 500;
constexpr double kDialRadius = 150.0;

// The turn of `rotation` from `reference` about the vertical of side B (radians; the whole angle, unsigned,
// without a vertical).
double TurnAboutVertical(const Eigen::Matrix3d& rotation, const Eigen::Matrix3d& reference,
                         const GroupManhattanFrame& frame_b) {
  const Eigen::Vector3d turn = AngleAxisFromRotationMatrix(rotation * reference.transpose());
  return frame_b.has_up ? turn.dot(frame_b.up) : turn.norm();
}

cv::Point2d OnDial(const cv::Point2d& centre, double angle_rad, double radius) {
  return centre + cv::Point2d(std::sin(angle_rad), -std::cos(angle_rad)) * radius;
}

void DrawPanel(const CameraGroup& group, const BridgeDecision& decision, cv::Mat panel) {
  const ManhattanBridge& manhattan = decision.manhattan;
  const CandidateVote& vote = manhattan.vote;
  const Eigen::Matrix3d& reference = vote.candidates[vote.winner];
  const cv::Point2d centre(kPanelWidth / 2.0, 250.0);
  const cv::Scalar black(0, 0, 0), grey(170, 170, 170), red(40, 39, 214);
  const std::string& subject = group.subject;
  const std::string shown = subject.size() <= 48 ? subject : "..." + subject.substr(subject.size() - 45);
  cv::putText(panel, shown, {12, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(panel,
              std::string(BridgeVerdictName(decision.verdict)) + ", " + std::to_string(vote.candidates.size()) +
                  " candidates, " + std::to_string(decision.pairs.size()) + " pairs",
              {12, 46}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::circle(panel, centre, static_cast<int>(kDialRadius), grey, 1, cv::LINE_AA);
  for (size_t c = 0; c < vote.candidates.size(); ++c) {
    const double angle = TurnAboutVertical(vote.candidates[c], reference, manhattan.group_frame);
    const double p = vote.probability[c];
    const int shade = static_cast<int>(200 * (1.0 - p));
    const cv::Point2d tip = OnDial(centre, angle, kDialRadius * (0.2 + 0.8 * p));
    cv::line(panel, centre, tip, cv::Scalar(shade, shade, shade), 2 + static_cast<int>(4 * p), cv::LINE_AA);
    cv::putText(panel, "p " + FixedDecimals(p, 3), OnDial(centre, angle, kDialRadius + 28) - cv::Point2d(22, -4),
                cv::FONT_HERSHEY_SIMPLEX, 0.42, black, 1, cv::LINE_AA);
  }
  for (size_t k = 0; k < decision.pairs.size(); ++k) {
    const double angle = TurnAboutVertical(decision.pairs[k].b_from_a, reference, manhattan.group_frame);
    const bool agrees = k < decision.consensus.is_inlier.size() && decision.consensus.is_inlier[k];
    cv::circle(panel, OnDial(centre, angle, kDialRadius), 4, agrees ? cv::Scalar(60, 60, 60) : grey, cv::FILLED,
               cv::LINE_AA);
  }
  const double consensus = TurnAboutVertical(decision.consensus.b_from_a, reference, manhattan.group_frame);
  cv::line(panel, OnDial(centre, consensus, kDialRadius - 12), OnDial(centre, consensus, kDialRadius + 12), red, 2,
           cv::LINE_AA);
  cv::putText(panel,
              (vote.decisive ? "chosen, p " : "most probable, p ") + FixedDecimals(vote.probability[vote.winner], 4) +
                  (vote.decisive ? "" : " (not decisive)"),
              {12, kPanelHeight - 40}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  cv::putText(panel,
              "candidate sigma " + FixedDecimals(vote.candidate_sigma_deg, 2) + " deg, " +
                  FixedDecimals(vote.num_independent, 0) + " independent images",
              {12, kPanelHeight - 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
}

}  // namespace

bool HasBridgeCandidates(const BridgeDecisions& bridges) {
  for (const BridgeDecision& decision : bridges.decisions) {
    if (decision.has_manhattan && decision.manhattan.voted) return true;
  }
  return false;
}

cv::Mat DrawBridgeCandidates(const BridgeDecisions& bridges) {
  std::vector<size_t> drawn;
  for (size_t g = 0; g < bridges.decisions.size(); ++g) {
    if (bridges.decisions[g].has_manhattan && bridges.decisions[g].manhattan.voted) drawn.push_back(g);
  }
  const int panels = std::max<int>(1, drawn.size());
  cv::Mat image(kPanelHeight + 44, panels * kPanelWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t k = 0; k < drawn.size(); ++k) {
    DrawPanel(bridges.groups[drawn[k]], bridges.decisions[drawn[k]],
              image(cv::Rect(static_cast<int>(k) * kPanelWidth, 0, kPanelWidth, kPanelHeight)));
  }
  cv::putText(image, "spokes: candidates as turns about the vertical from the most probable one",
              {12, kPanelHeight + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(image, "rim dots: image pairs across (grey: disagree); red tick: their consensus",
              {12, kPanelHeight + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return image;
}

}  // namespace colmapx
