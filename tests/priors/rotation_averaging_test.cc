// Rotation averaging on synthetic view graphs with known ground truth, noise and outliers.
#include "priors/rotation_averaging.h"
#include "common/units.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "common/rotation_conventions.h"
#include "tests/support/synthetic_view_graph.h"

namespace colmapx {
namespace {

constexpr double kDeg = DegToRad(1.0);
using testing::AlignedErrorsDeg;
using testing::MakeGraph;
using testing::Perturb;
using testing::SyntheticGraph;

TEST(RotationAveraging, SpanningTreeIsExactWithoutNoise) {
  const SyntheticGraph graph = MakeGraph(30, 6, 1.0, 0.0, 1);
  std::vector<RelativeRotationEdge> exact = graph.edges;
  for (auto& edge : exact) {
    edge.cam2_from_cam1 = RelativeRotation(graph.truth.at(edge.image_id1), graph.truth.at(edge.image_id2));
  }
  std::vector<ImageId> gauges;
  std::vector<ImageId> ids;
  for (const auto& [id, R] : graph.truth) ids.push_back(id);
  std::vector<std::pair<ImageId, ImageId>> links;
  for (const auto& e : exact) links.emplace_back(e.image_id1, e.image_id2);
  const auto rotations = InitializeRotationsFromSpanningTree(exact, FindConnectedComponents(ids, links), {}, &gauges);
  ASSERT_EQ(gauges.size(), 1u);
  EXPECT_LT(AlignedErrorsDeg(rotations, graph.truth).back(), 1e-6);
}

TEST(RotationAveraging, RecoversGroundTruthWithNoiseAndTenPercentOutliers) {
  const SyntheticGraph graph = MakeGraph(200, 12, 1.0, 0.10, 2);
  const RotationAveragingResult result = AverageRotations(graph.edges, RotationAveragingOptions());
  ASSERT_EQ(result.cam_from_world.size(), 200u);
  EXPECT_EQ(result.components.components.size(), 1u);
  const std::vector<double> errors = AlignedErrorsDeg(result.cam_from_world, graph.truth);
  const double median = errors[errors.size() / 2];
  EXPECT_LT(median, 0.6);  // 1 deg edge noise averaged over ~12 edges per image
  EXPECT_LT(errors.back(), 2.0);
  // Every outlier is rejected and almost every good edge kept.
  int rejected_good = 0, kept_outliers = 0;
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    if (graph.is_outlier[e] && result.edge_is_inlier[e]) ++kept_outliers;
    if (!graph.is_outlier[e] && !result.edge_is_inlier[e]) ++rejected_good;
  }
  EXPECT_EQ(kept_outliers, 0);
  EXPECT_LE(rejected_good, static_cast<int>(graph.edges.size() / 100));

  // The plain chordal L2 baseline is pulled by the outliers: robustness is what makes the difference.
  const std::vector<double> chordal = AlignedErrorsDeg(ChordalL2Rotations(graph.edges), graph.truth);
  EXPECT_GT(chordal[chordal.size() / 2], 3.0 * median);
}

TEST(RotationAveraging, UncertainPriorsBridgeTwoPreciseClusters) {
  // Two clusters measured to 0.2 deg, joined only by four priors of sigma 10 deg (as from the network).
  SyntheticGraph a = MakeGraph(20, 8, 0.2, 0.0, 3, 1);
  SyntheticGraph b = MakeGraph(20, 8, 0.2, 0.0, 4, 101);
  std::unordered_map<ImageId, Eigen::Matrix3d> truth = a.truth;
  truth.insert(b.truth.begin(), b.truth.end());
  std::vector<RelativeRotationEdge> edges = a.edges;
  edges.insert(edges.end(), b.edges.begin(), b.edges.end());
  std::mt19937 rng(5);
  for (int k = 0; k < 4; ++k) {
    RelativeRotationEdge prior;
    prior.image_id1 = 1 + 3 * k;
    prior.image_id2 = 101 + 4 * k;
    prior.sigma_rad = 10.0 * kDeg;
    prior.source = EdgeSource::kRotationPrior;
    prior.cam2_from_cam1 =
        Perturb(RelativeRotation(truth[prior.image_id1], truth[prior.image_id2]), prior.sigma_rad, &rng);
    edges.push_back(prior);
  }
  const RotationAveragingResult result = AverageRotations(edges, RotationAveragingOptions());
  EXPECT_EQ(result.components.components.size(), 1u);
  for (size_t e = edges.size() - 4; e < edges.size(); ++e) EXPECT_TRUE(result.edge_is_inlier[e]);
  // Inside each cluster the precise edges dominate; across, the error is that of the averaged priors.
  double worst_within = 0.0, worst_across = 0.0;
  for (const auto& [i, Ri] : result.cam_from_world) {
    for (const auto& [j, Rj] : result.cam_from_world) {
      const double error = GeodesicErrorDeg(RelativeRotation(Ri, Rj), RelativeRotation(truth[i], truth[j]));
      ((i < 100) == (j < 100) ? worst_within : worst_across) =
          std::max((i < 100) == (j < 100) ? worst_within : worst_across, error);
    }
  }
  EXPECT_LT(worst_within, 0.5);
  EXPECT_LT(worst_across, 15.0);
}

// Large graphs take the matrix-free conjugate gradients, small ones sparse Cholesky: on one graph, both
// give the same rotations and keep the same edges.
TEST(RotationAveraging, MatrixFreeSolverAgreesWithTheDirectOne) {
  const SyntheticGraph graph = MakeGraph(400, 12, 1.0, 0.10, 3);
  RotationAveragingOptions direct, matrix_free;
  direct.max_direct_solver_images = 1000;
  matrix_free.max_direct_solver_images = 10;
  for (RotationAveragingOptions* options : {&direct, &matrix_free}) options->refine_with_ceres = false;
  const RotationAveragingResult a = AverageRotations(graph.edges, direct);
  const RotationAveragingResult b = AverageRotations(graph.edges, matrix_free);
  ASSERT_EQ(a.cam_from_world.size(), b.cam_from_world.size());
  double largest_difference = 0.0;
  for (const auto& [id, R] : a.cam_from_world) {
    largest_difference = std::max(largest_difference, GeodesicErrorDeg(R, b.cam_from_world.at(id)));
  }
  EXPECT_LT(largest_difference, 1e-3);
  EXPECT_EQ(a.edge_is_inlier, b.edge_is_inlier);
  const std::vector<double> errors = AlignedErrorsDeg(b.cam_from_world, graph.truth);
  EXPECT_LT(errors[errors.size() / 2], 0.6);
}

TEST(RotationAveraging, KeepsComponentsApartAndHonoursTheGivenGauge) {
  SyntheticGraph a = MakeGraph(10, 4, 0.5, 0.0, 6, 1);
  SyntheticGraph b = MakeGraph(10, 4, 0.5, 0.0, 7, 51);
  std::vector<RelativeRotationEdge> edges = a.edges;
  edges.insert(edges.end(), b.edges.begin(), b.edges.end());
  const std::unordered_map<ImageId, Eigen::Matrix3d> initial = {{55, b.truth.at(55)}};
  const RotationAveragingResult result = AverageRotations(edges, RotationAveragingOptions(), initial);
  ASSERT_EQ(result.components.components.size(), 2u);
  EXPECT_TRUE(std::count(result.gauge_image_ids.begin(), result.gauge_image_ids.end(), 55));
  EXPECT_LT(GeodesicErrorDeg(result.cam_from_world.at(55), b.truth.at(55)), 1e-9);
  // Component b is in the frame of the given rotation: absolute errors are small there.
  for (ImageId id = 51; id < 61; ++id) EXPECT_LT(GeodesicErrorDeg(result.cam_from_world.at(id), b.truth.at(id)), 1.5);
}

TEST(RotationAveraging, RejectsInvalidEdges) {
  RelativeRotationEdge edge;
  edge.image_id1 = 1;
  edge.image_id2 = 2;
  edge.sigma_rad = 0.1;
  RelativeRotationEdge bad = edge;
  bad.cam2_from_cam1(0, 0) = NAN;
  EXPECT_THROW(AverageRotations({bad}, {}), std::invalid_argument);
  bad = edge;
  bad.cam2_from_cam1 *= 2.0;
  EXPECT_THROW(AverageRotations({bad}, {}), std::invalid_argument);
  bad = edge;
  bad.sigma_rad = 0.0;
  EXPECT_THROW(AverageRotations({bad}, {}), std::invalid_argument);
  bad = edge;
  bad.image_id2 = 1;
  EXPECT_THROW(AverageRotations({bad}, {}), std::invalid_argument);
  EXPECT_NO_THROW(AverageRotations({edge}, {}));
}

}  // namespace
}  // namespace colmapx
