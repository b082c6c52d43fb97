// The rotation_priors table of colmap_patches/0002 in the real patched COLMAP Database, read back with
// raw SQLite and by the stock Debian colmap binary.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "base/database.h"
#include "common/rotation_conventions.h"
#include "tests/support/test_support.h"

namespace colmapx {
namespace {

using testing::RunCommand;

QuaternionWxyz RandomQuaternion(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  return CanonicalQuaternion(QuaternionWxyz(normal(*rng), normal(*rng), normal(*rng), normal(*rng)));
}

// Rows of rotation_priors exactly as stored, read without COLMAP.
struct StoredRow {
  int64_t image_id1, image_id2;
  QuaternionWxyz q;
  bool sigma_is_null, covariance_is_null;
  Eigen::Matrix3d covariance;
  std::string source;
};

std::vector<StoredRow> ReadStoredRows(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db,
                               "SELECT image_id1, image_id2, qw, qx, qy, qz, sigma IS NULL, covariance, source "
                               "FROM rotation_priors ORDER BY pair_id",
                               -1, &stmt, nullptr),
            SQLITE_OK);
  std::vector<StoredRow> rows;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    StoredRow row;
    row.image_id1 = sqlite3_column_int64(stmt, 0);
    row.image_id2 = sqlite3_column_int64(stmt, 1);
    for (int i = 0; i < 4; ++i) row.q(i) = sqlite3_column_double(stmt, 2 + i);
    row.sigma_is_null = sqlite3_column_int(stmt, 6) != 0;
    row.covariance_is_null = sqlite3_column_type(stmt, 7) == SQLITE_NULL;
    if (!row.covariance_is_null) {
      EXPECT_EQ(sqlite3_column_bytes(stmt, 7), 72);
      memcpy(row.covariance.data(), sqlite3_column_blob(stmt, 7), 72);
    }
    row.source = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 8));
    rows.push_back(row);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

class RotationPriorsDatabase : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = testing::ScratchFolder(::testing::UnitTest::GetInstance()->current_test_info()->name());
    path_ = (folder_ / "database.db").string();
    testing::MakeDatabaseWithImages(path_, {"image0.png", "image1.png", "image2.png"});
    image_ids_ = {1, 2, 3};
  }

  std::filesystem::path folder_;
  std::string path_;
  std::vector<colmap::image_t> image_ids_;
};

TEST_F(RotationPriorsDatabase, CanonicalOrderWithInversionOnSwappedPairs) {
  std::mt19937 rng(1);
  const QuaternionWxyz world_to_cam_a = RandomQuaternion(&rng), world_to_cam_b = RandomQuaternion(&rng);
  const colmap::image_t a = image_ids_[0], b = image_ids_[2];
  ASSERT_LT(a, b);
  colmap::Database database(path_);
  colmap::RotationPrior prior;
  prior.qvec = RelativeRotation(world_to_cam_b, world_to_cam_a);  // cam_a_from_cam_b, for the order (b, a)
  prior.sigma = 0.05;
  prior.source = "test-ground-truth";
  prior.score = 0.9;
  database.WriteRotationPrior(b, a, prior);

  const std::vector<StoredRow> rows = ReadStoredRows(path_);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].image_id1, a);
  EXPECT_EQ(rows[0].image_id2, b);
  const QuaternionWxyz b_from_a = RelativeRotation(world_to_cam_a, world_to_cam_b);
  EXPECT_LT(SignInvariantQuaternionDistance(rows[0].q, b_from_a), 1e-12);
  EXPECT_FALSE(rows[0].sigma_is_null);
  EXPECT_TRUE(rows[0].covariance_is_null);
  EXPECT_EQ(rows[0].source, "test-ground-truth");

  EXPECT_TRUE(database.ExistsRotationPrior(a, b));
  EXPECT_TRUE(database.ExistsRotationPrior(b, a));
  EXPECT_FALSE(database.ExistsRotationPrior(a, image_ids_[1]));
  const colmap::RotationPrior forward = database.ReadRotationPrior(a, b);
  const colmap::RotationPrior backward = database.ReadRotationPrior(b, a);
  EXPECT_LT(SignInvariantQuaternionDistance(forward.qvec, b_from_a), 1e-12);
  EXPECT_LT(SignInvariantQuaternionDistance(backward.qvec, prior.qvec), 1e-12);
  EXPECT_DOUBLE_EQ(backward.sigma, 0.05);
  EXPECT_DOUBLE_EQ(backward.score, 0.9);
  EXPECT_FALSE(backward.HasCovariance());

  std::vector<colmap::image_pair_t> pair_ids;
  std::vector<colmap::RotationPrior> priors;
  database.ReadAllRotationPriors(&pair_ids, &priors);
  ASSERT_EQ(pair_ids.size(), 1u);
  EXPECT_EQ(pair_ids[0], colmap::Database::ImagePairToPairId(a, b));
  EXPECT_LT(SignInvariantQuaternionDistance(priors[0].qvec, b_from_a), 1e-12);
}

TEST_F(RotationPriorsDatabase, CovarianceFollowsTheInvertedRotation) {
  std::mt19937 rng(2);
  const colmap::image_t a = image_ids_[0], b = image_ids_[1];
  colmap::Database database(path_);
  // A prior on cam_a_from_cam_b (order b, a) whose error is a known small rotation d, in camera a's frame.
  const Eigen::Matrix3d R_ab = RotationMatrixFromQuaternion(RandomQuaternion(&rng));  // cam_a_from_cam_b
  const Eigen::Vector3d d(2e-5, -1e-5, 3e-5);
  colmap::RotationPrior prior;
  prior.qvec = QuaternionFromRotationMatrix(R_ab);
  prior.covariance = d * d.transpose();
  prior.source = "test";
  database.WriteRotationPrior(b, a, prior);

  // The same error seen on the stored cam_b_from_cam_a, derived numerically from the perturbed rotation.
  const Eigen::Matrix3d R_ab_perturbed = RotationMatrixFromAngleAxis(d) * R_ab;
  const Eigen::Matrix3d R_ba = R_ab.transpose();
  const Eigen::Vector3d d_ba = AngleAxisFromRotationMatrix(R_ab_perturbed.transpose() * R_ba.transpose());
  const Eigen::Matrix3d expected = d_ba * d_ba.transpose();

  const std::vector<StoredRow> rows = ReadStoredRows(path_);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_FALSE(rows[0].covariance_is_null);
  EXPECT_TRUE(rows[0].sigma_is_null);
  EXPECT_LT((rows[0].covariance - expected).norm(), 1e-3 * expected.norm());
  // Reading in the written order gives the written covariance back.
  EXPECT_LT((database.ReadRotationPrior(b, a).covariance - prior.covariance).norm(), 1e-20);
  EXPECT_TRUE(database.ReadRotationPrior(a, b).HasCovariance());
}

TEST_F(RotationPriorsDatabase, ReplaceDeleteClearAndReopen) {
  {
    colmap::Database database(path_);
    colmap::RotationPrior prior;
    prior.source = "first";
    database.WriteRotationPrior(image_ids_[0], image_ids_[1], prior);
    prior.source = "second";
    database.WriteRotationPrior(image_ids_[1], image_ids_[0], prior);  // same pair: replaces
    database.WriteRotationPrior(image_ids_[1], image_ids_[2], prior);
    EXPECT_EQ(database.NumRotationPriors(), 2u);
  }
  colmap::Database database(path_);  // reopening keeps the rows (create-if-missing)
  EXPECT_EQ(database.NumRotationPriors(), 2u);
  EXPECT_EQ(database.ReadRotationPrior(image_ids_[0], image_ids_[1]).source, "second");
  EXPECT_TRUE(std::isnan(database.ReadRotationPrior(image_ids_[0], image_ids_[1]).score));
  database.DeleteRotationPrior(image_ids_[1], image_ids_[0]);
  EXPECT_EQ(database.NumRotationPriors(), 1u);
  EXPECT_FALSE(database.ExistsRotationPrior(image_ids_[0], image_ids_[1]));
  database.ClearRotationPriors();
  EXPECT_EQ(database.NumRotationPriors(), 0u);
  database.WriteRotationPrior(image_ids_[0], image_ids_[2], colmap::RotationPrior());
  database.ClearAllTables();
  EXPECT_EQ(database.NumRotationPriors(), 0u);
}

TEST_F(RotationPriorsDatabase, StockDebianColmapReadsTheDatabase) {
  {
    colmap::Database database(path_);
    colmap::FeatureKeypoints keypoints;
    for (int i = 0; i < 20; ++i) keypoints.emplace_back(10.0f + i, 20.0f + i);
    colmap::FeatureMatches matches;
    for (int i = 0; i < 20; ++i) matches.emplace_back(i, i);
    for (const colmap::image_t id : image_ids_) database.WriteKeypoints(id, keypoints);
    database.WriteMatches(image_ids_[0], image_ids_[1], matches);
    colmap::RotationPrior prior;
    prior.source = "test";
    prior.sigma = 0.1;
    database.WriteRotationPrior(image_ids_[0], image_ids_[2], prior);
  }
  const std::string empty = (folder_ / "empty.db").string();
  const std::string merged = (folder_ / "merged.db").string();
  const auto created = RunCommand(testing::DebianColmap() + " database_creator --database_path " + empty);
  ASSERT_EQ(created.exit_code, 0) << created.output;
  const auto merge = RunCommand(testing::DebianColmap() + " database_merger --database_path1 " + path_ +
                                " --database_path2 " + empty + " --merged_database_path " + merged);
  ASSERT_EQ(merge.exit_code, 0) << merge.output;

  colmap::Database result(merged);
  EXPECT_EQ(result.NumImages(), 3u);
  EXPECT_EQ(result.NumKeypoints(), 60u);
  EXPECT_EQ(result.NumMatches(), 20u);
  // The stock binary opened our database and left the priors in place.
  const std::vector<StoredRow> rows = ReadStoredRows(path_);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].source, "test");
}

}  // namespace
}  // namespace colmapx
