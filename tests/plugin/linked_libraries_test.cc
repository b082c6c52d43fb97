// COLMAP, LibTorch, OpenCV and Ceres in one process, as in the colmap-extended binary: one glog/gflags
// (COLMAP initializes glog, LibTorch logs through the same library), one C++ ABI, and each library's
// rotation code agreeing with the project's conventions; and one BLAS, OpenBLAS, for all of them.
#include <dlfcn.h>

#include <climits>
#include <cstdlib>
#include <random>
#include <string>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <glog/logging.h>
#include <gtest/gtest.h>
#include <torch/torch.h>
#include <opencv2/calib3d.hpp>

#include "base/database.h"
#include "base/pose.h"
#include "common/rotation_conventions.h"
#include "model/quaternion_loss.h"
#include "util/logging.h"

namespace colmapx {
namespace {

struct RotatedVectorResidual {
  RotatedVectorResidual(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : from_(from), to_(to) {}
  template <typename T>
  bool operator()(const T* angle_axis, T* residual) const {
    const T from[3] = {T(from_.x()), T(from_.y()), T(from_.z())};
    T rotated[3];
    ceres::AngleAxisRotatePoint(angle_axis, from, rotated);
    for (int i = 0; i < 3; ++i) residual[i] = rotated[i] - T(to_(i));
    return true;
  }
  Eigen::Vector3d from_, to_;
};

TEST(LinkedLibraries, ColmapTorchOpenCvAndCeresShareOneProcess) {
  static char name[] = "linked_libraries_test";
  static char* argv[] = {name, nullptr};
  colmap::InitializeGlog(argv);
  LOG(INFO) << "glog initialized once for COLMAP and LibTorch";

  // COLMAP: a database in memory, with the patched rotation_priors table.
  colmap::Database database(":memory:");
  EXPECT_EQ(database.NumRotationPriors(), 0u);

  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  const QuaternionWxyz q = CanonicalQuaternion(QuaternionWxyz(normal(rng), normal(rng), normal(rng), normal(rng)));
  const Eigen::Matrix3d R = RotationMatrixFromQuaternion(q);

  // COLMAP's own quaternion code uses the same layout and handedness.
  EXPECT_LT((colmap::QuaternionToRotationMatrix(q) - R).norm(), 1e-12);

  // The network's training distance (LibTorch, on quaternions, either sign) agrees with the conventions'.
  const QuaternionWxyz other = CanonicalQuaternion(QuaternionWxyz(normal(rng), normal(rng), normal(rng), normal(rng)));
  const auto as_tensor = [](const QuaternionWxyz& quaternion) {
    return torch::tensor({quaternion(0), quaternion(1), quaternion(2), quaternion(3)}, torch::kFloat64).view({1, 4});
  };
  const double expected = SignInvariantQuaternionDistance(q, other);
  ASSERT_GT(expected, 0.01);
  for (const QuaternionWxyz& sign : {q, QuaternionWxyz(-q)}) {
    EXPECT_NEAR(SignInvariantQuaternionDistances(as_tensor(sign), as_tensor(other))[0].item<double>(), expected, 1e-12);
  }

  // OpenCV's Rodrigues agrees with the conventions' angle-axis.
  cv::Mat R_cv(3, 3, CV_64F), rvec;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R_cv.at<double>(r, c) = R(r, c);
  cv::Rodrigues(R_cv, rvec);
  const Eigen::Vector3d angle_axis = AngleAxisFromRotationMatrix(R);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(rvec.at<double>(i), angle_axis(i), 1e-9);

  // Ceres recovers the rotation from rotated vectors.
  ceres::Problem problem;
  double estimate[3] = {0.0, 0.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d v(normal(rng), normal(rng), normal(rng));
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<RotatedVectorResidual, 3, 3>(new RotatedVectorResidual(v, R * v)), nullptr,
        estimate);
  }
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  // 1e-4 deg: the acos of the geodesic error cannot resolve less than about 1e-6 deg.
  EXPECT_LT(GeodesicErrorDeg(RotationMatrixFromAngleAxis(Eigen::Vector3d(estimate)), R), 1e-4) << summary.BriefReport();
}

// The file that the process's sgemm_ (LibTorch's fp32 matrix products) comes from, links resolved.
std::string LibraryDefining(const char* symbol) {
  void* address = dlsym(RTLD_DEFAULT, symbol);
  Dl_info info;
  if (address == nullptr || dladdr(address, &info) == 0 || info.dli_fname == nullptr) return "";
  char resolved[PATH_MAX];
  return realpath(info.dli_fname, resolved) != nullptr ? resolved : info.dli_fname;
}

TEST(LinkedLibraries, MatrixProductsRunOnOpenBlas) {
  // ATLAS's single-threaded Fortran BLAS, linked ahead of libblas.so.3, made training 1.7x slower
  // (cmake/PatchedColmap.cmake). libblas.so.3 is OpenBLAS where scripts/install_deps.sh set the alternative.
  const torch::Tensor a = torch::rand({64, 64});
  EXPECT_TRUE(torch::allclose(torch::mm(a, torch::eye(64)), a));
  const std::string sgemm = LibraryDefining("sgemm_");
  EXPECT_NE(sgemm.find("openblas"), std::string::npos)
      << "sgemm_ comes from '" << sgemm << "'; run scripts/install_deps.sh and reconfigure the build";
  EXPECT_EQ(sgemm.find("atlas"), std::string::npos) << sgemm;
}

}  // namespace
}  // namespace colmapx
