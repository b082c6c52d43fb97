// BuildViewGraph on a real database: which verified pairs become edges and with what rotation and sigma,
// one star of edges per model, and priors with their stored or default sigma.
#include <gtest/gtest.h>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "common/units.h"
#include "plugin/sfm/view_graph.h"
#include "tests/support/synthetic_workspace.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

const RelativeRotationEdge* FindEdge(const ViewGraph& graph, ImageId a, ImageId b, EdgeSource source) {
  for (const RelativeRotationEdge& edge : graph.edges) {
    if (edge.image_id1 == a && edge.image_id2 == b && edge.source == source) return &edge;
  }
  return nullptr;
}

TEST(ViewGraph, EdgesFromVerifiedPairsModelsAndPriors) {
  const std::filesystem::path folder = testing::ScratchFolder("view_graph");
  const std::string database_path = (folder / "database.db").string();
  testing::MakeDatabaseWithImages(database_path, {"a.png", "b.png", "c.png", "d.png", "e.png"});
  const QuaternionWxyz turn = QuaternionFromRotationMatrix(RelativeRotationFromYawPitchRoll(30.0, 5.0, 0.0));
  {
    colmap::Database database(database_path);
    const auto add_pair = [&](colmap::image_t a, colmap::image_t b, int inliers, int config) {
      colmap::TwoViewGeometry geometry;
      geometry.config = config;
      geometry.qvec = turn;  // a stored relative pose: no decomposition needed
      geometry.tvec = Eigen::Vector3d(1, 0, 0);
      for (int k = 0; k < inliers; ++k) geometry.inlier_matches.emplace_back(k, k);
      database.WriteTwoViewGeometry(a, b, geometry);
    };
    add_pair(1, 2, 400, colmap::TwoViewGeometry::CALIBRATED);
    add_pair(2, 3, 10, colmap::TwoViewGeometry::CALIBRATED);     // below min_num_inliers
    add_pair(3, 4, 200, colmap::TwoViewGeometry::UNCALIBRATED);  // no metric rotation
    colmap::RotationPrior with_sigma, without_sigma;
    with_sigma.qvec = turn;
    with_sigma.sigma = DegToRad(3.0);
    without_sigma.qvec = QuaternionWxyz(1, 0, 0, 0);
    database.WriteRotationPrior(4, 5, with_sigma);
    database.WriteRotationPrior(1, 5, without_sigma);
  }
  testing::WriteTextModelWithoutPoints(folder / "sparse", {{1, "a.png"}, {2, "b.png"}, {3, "c.png"}});
  const std::vector<SparseModel> models =
      ReadModelsOfDatabase((folder / "sparse").string(), ReadDatabaseImageNames(database_path), database_path);

  ViewGraphOptions options;
  const ViewGraph graph = BuildViewGraph(database_path, models, options);
  EXPECT_EQ(graph.image_names.size(), 5u);
  EXPECT_EQ(graph.edges.size(), 1u + 2u + 2u);  // one verified pair, a star of 2 in the model, 2 priors

  const RelativeRotationEdge* verified = FindEdge(graph, 1, 2, EdgeSource::kTwoViewGeometry);
  ASSERT_NE(verified, nullptr);
  EXPECT_LT(GeodesicErrorDeg(verified->cam2_from_cam1, RotationMatrixFromQuaternion(turn)), 1e-9);
  EXPECT_EQ(verified->num_inliers, 400);
  EXPECT_DOUBLE_EQ(verified->sigma_rad, DegToRad(options.two_view_sigma_deg_at_100_inliers * 0.5));
  EXPECT_EQ(FindEdge(graph, 2, 3, EdgeSource::kTwoViewGeometry), nullptr);
  EXPECT_EQ(FindEdge(graph, 3, 4, EdgeSource::kTwoViewGeometry), nullptr);

  for (const ImageId other : {2u, 3u}) {
    const RelativeRotationEdge* inside = FindEdge(graph, 1, other, EdgeSource::kModel);
    ASSERT_NE(inside, nullptr) << other;
    EXPECT_DOUBLE_EQ(inside->sigma_rad, DegToRad(options.model_sigma_deg));
  }
  const RelativeRotationEdge* prior = FindEdge(graph, 4, 5, EdgeSource::kRotationPrior);
  ASSERT_NE(prior, nullptr);
  EXPECT_DOUBLE_EQ(prior->sigma_rad, DegToRad(3.0));
  const RelativeRotationEdge* default_sigma = FindEdge(graph, 1, 5, EdgeSource::kRotationPrior);
  ASSERT_NE(default_sigma, nullptr);
  EXPECT_DOUBLE_EQ(default_sigma->sigma_rad, DegToRad(options.default_prior_sigma_deg));

  options.use_rotation_priors = false;
  options.use_models = false;
  options.min_num_inliers = 5;
  const ViewGraph verified_only = BuildViewGraph(database_path, models, options);
  EXPECT_EQ(verified_only.edges.size(), 2u);  // 1-2 and now 2-3
  EXPECT_NE(FindEdge(verified_only, 2, 3, EdgeSource::kTwoViewGeometry), nullptr);
}

// A network prior that claims half or more overlap (optical axes less than half the field of view apart) for
// a pair matching tried and could not verify is contradicted by the images and left out, and so is one for a
// pair matching never tried (nothing checked the claim); a prior claiming no overlap, one from another
// source, or one for a verified pair is kept.
TEST(ViewGraph, NetworkPriorsClaimingAnOverlapMatchingDidNotVerifyAreLeftOut) {
  const std::filesystem::path folder = testing::ScratchFolder("view_graph_contradicted");
  const std::string database_path = (folder / "database.db").string();
  testing::MakeDatabaseWithImages(database_path, {"a.png", "b.png", "c.png", "d.png"});  // 65 deg wide
  {
    colmap::Database database(database_path);
    for (const colmap::image_t other : {2, 3, 4}) database.WriteTwoViewGeometry(1, other, colmap::TwoViewGeometry());
    const auto write_prior = [&](colmap::image_t a, colmap::image_t b, double yaw_deg, const std::string& source) {
      colmap::RotationPrior prior;
      prior.qvec = QuaternionFromRotationMatrix(RelativeRotationFromYawPitchRoll(yaw_deg, 0.0, 0.0));
      prior.sigma = DegToRad(5.0);
      prior.source = source;
      database.WriteRotationPrior(a, b, prior);
    };
    write_prior(1, 2, 10.0, "rotation_network:compact:x");   // claims overlap, matching failed: contradicted
    write_prior(1, 3, 120.0, "rotation_network:compact:x");  // claims none
    write_prior(1, 4, 10.0, "surveyed");                     // not the network's
    write_prior(2, 3, 10.0, "rotation_network:compact:x");   // never matched: unchecked
    write_prior(3, 4, 120.0, "rotation_network:compact:x");  // never matched, claims none
  }
  ViewGraphOptions options;
  options.use_models = false;
  const ViewGraph graph = BuildViewGraph(database_path, {}, options);
  ASSERT_EQ(graph.contradicted_priors.size(), 2u);
  EXPECT_EQ(graph.contradicted_priors[0].image_id1, 1u);
  EXPECT_EQ(graph.contradicted_priors[0].image_id2, 2u);
  EXPECT_TRUE(graph.contradicted_priors[0].matching_tried);
  EXPECT_NEAR(graph.contradicted_priors[0].axis_angle_deg, 10.0, 1e-6);
  EXPECT_NEAR(graph.contradicted_priors[0].half_fov_deg, RadToDeg(std::atan(320.0 / 500.0)), 1e-6);
  EXPECT_EQ(graph.contradicted_priors[1].image_id1, 2u);
  EXPECT_EQ(graph.contradicted_priors[1].image_id2, 3u);
  EXPECT_FALSE(graph.contradicted_priors[1].matching_tried);
  for (const auto& [a, b] : std::vector<std::pair<ImageId, ImageId>>{{1, 2}, {2, 3}}) {
    EXPECT_EQ(FindEdge(graph, a, b, EdgeSource::kRotationPrior), nullptr) << a << "-" << b;
  }
  for (const auto& [a, b] : std::vector<std::pair<ImageId, ImageId>>{{1, 3}, {1, 4}, {3, 4}}) {
    EXPECT_NE(FindEdge(graph, a, b, EdgeSource::kRotationPrior), nullptr) << a << "-" << b;
  }
  options.drop_contradicted_priors = false;
  const ViewGraph kept = BuildViewGraph(database_path, {}, options);
  EXPECT_NE(FindEdge(kept, 1, 2, EdgeSource::kRotationPrior), nullptr);
  EXPECT_NE(FindEdge(kept, 2, 3, EdgeSource::kRotationPrior), nullptr);
}

// Pairs stored as COLMAP 3.8's matchers leave them (E and F, no pose): the graph decomposes E from a sample
// of the inliers, on several threads, and must choose the true one of its four decompositions every time.
TEST(ViewGraph, DecomposedEssentialMatricesGiveTheTrueRotations) {
  testing::SyntheticWorkspaceOptions options;
  options.num_images = 60;
  options.num_walks = 2;
  const testing::SyntheticWorkspace workspace =
      MakeSyntheticWorkspace(testing::ScratchFolder("view_graph_decomposition"), options);
  for (const int num_threads : {1, 2}) {
    ViewGraphOptions graph_options;
    graph_options.num_threads = num_threads;
    const ViewGraph graph = BuildViewGraph(workspace.database.string(), {}, graph_options);
    ASSERT_EQ(static_cast<int>(graph.edges.size()), workspace.num_verified_pairs);
    double worst_deg = 0.0;
    for (const RelativeRotationEdge& edge : graph.edges) {
      ASSERT_EQ(edge.source, EdgeSource::kTwoViewGeometry);
      worst_deg = std::max(worst_deg, GeodesicErrorDeg(edge.cam2_from_cam1,
                                                       RelativeRotation(workspace.cam_from_world.at(edge.image_id1),
                                                                        workspace.cam_from_world.at(edge.image_id2))));
    }
    EXPECT_LT(worst_deg, 1e-3) << num_threads << " threads";  // the twisted decomposition is 180 deg off
  }
}

}  // namespace
}  // namespace colmapx
