#include "model/quaternion_rows.h"

#include <stdexcept>
#include <string>

namespace colmapx {
namespace {

void CheckShape(const torch::Tensor& quaternions) {
  if (quaternions.dim() != 2 || quaternions.size(1) != 4) {
    throw std::invalid_argument("quaternion rows: expected a (B, 4) tensor, got shape " +
                                std::string(c10::str(quaternions.sizes())));
  }
}

}  // namespace

QuaternionWxyz QuaternionOfRow(const torch::Tensor& quaternions, int64_t row) {
  CheckShape(quaternions);
  if (row < 0 || row >= quaternions.size(0)) {
    throw std::invalid_argument("quaternion rows: row " + std::to_string(row) + " of a tensor of " +
                                std::to_string(quaternions.size(0)) + " rows");
  }
  const torch::Tensor q = quaternions[row].detach().to(torch::kCPU, torch::kDouble).contiguous();
  const auto a = q.accessor<double, 1>();
  return QuaternionWxyz(a[0], a[1], a[2], a[3]);
}

std::vector<QuaternionWxyz> QuaternionsOfRows(const torch::Tensor& quaternions) {
  CheckShape(quaternions);
  const torch::Tensor rows = quaternions.detach().to(torch::kCPU, torch::kDouble).contiguous();
  const auto a = rows.accessor<double, 2>();
  std::vector<QuaternionWxyz> result;
  result.reserve(rows.size(0));
  for (int64_t k = 0; k < rows.size(0); ++k) result.emplace_back(a[k][0], a[k][1], a[k][2], a[k][3]);
  return result;
}

}  // namespace colmapx
