#include "model/pair_augmentation.h"

#include "common/rotation_conventions.h"

namespace colmapx {
namespace {

torch::Tensor PerSample(const torch::Tensor& selected, int64_t dims) {
  std::vector<int64_t> shape(dims, 1);
  shape[0] = selected.size(0);
  return selected.view(shape);
}

torch::Tensor ComponentSigns(const double (&signs)[4]) {
  return torch::tensor({signs[0], signs[1], signs[2], signs[3]}, torch::kFloat32).view({1, 4});
}

}  // namespace

void SwapPairs(const torch::Tensor& selected, PairBatch& batch) {
  const torch::Tensor images = PerSample(selected, 4), rows = PerSample(selected, 2);
  std::tie(batch.images1, batch.images2) = std::make_tuple(torch::where(images, batch.images2, batch.images1),
                                                           torch::where(images, batch.images1, batch.images2));
  constexpr double kInverseSigns[4] = {1.0, -1.0, -1.0, -1.0};  // the conjugate of a unit quaternion
  batch.cam2_from_cam1 = torch::where(rows, batch.cam2_from_cam1 * ComponentSigns(kInverseSigns), batch.cam2_from_cam1);
  batch.views_deg = torch::where(rows, batch.views_deg.index_select(1, torch::tensor({2, 3, 0, 1})), batch.views_deg);
}

void MirrorPairs(const torch::Tensor& selected, PairBatch& batch) {
  const torch::Tensor images = PerSample(selected, 4), rows = PerSample(selected, 2);
  batch.images1 = torch::where(images, batch.images1.flip({3}), batch.images1);
  batch.images2 = torch::where(images, batch.images2.flip({3}), batch.images2);
  batch.cam2_from_cam1 =
      torch::where(rows, batch.cam2_from_cam1 * ComponentSigns(kMirroredPairQuaternionSigns), batch.cam2_from_cam1);
  constexpr double kYawsNegated[4] = {-1.0, 1.0, -1.0, 1.0};
  batch.views_deg = torch::where(rows, batch.views_deg * ComponentSigns(kYawsNegated), batch.views_deg);
}

}  // namespace colmapx
