// A (B, 4) tensor of w, x, y, z quaternions, row by row, as the conventions header's QuaternionWxyz.
#pragma once

#include <cstdint>
#include <vector>

#include <torch/torch.h>

#include "common/rotation_conventions.h"

namespace colmapx {

// Row `row` of a (B, 4) floating-point tensor, in double precision and as stored (not normalized).
// Throws std::invalid_argument unless the tensor is (B, 4) and row is one of its rows.
QuaternionWxyz QuaternionOfRow(const torch::Tensor& quaternions, int64_t row);

// Every row of a (B, 4) floating-point tensor, as QuaternionOfRow gives it.
std::vector<QuaternionWxyz> QuaternionsOfRows(const torch::Tensor& quaternions);

}  // namespace colmapx
