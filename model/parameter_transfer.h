// Copying trained tensors between modules: a whole module of the same configuration (a next training
// stage), or the tensors two different networks have in common (the backbone of one network to start
// another: all but the output convolution when their feature widths differ).
#pragma once

#include <vector>

#include <torch/torch.h>

namespace colmapx {

// Every parameter and buffer of `to` from the same-named one of `from`; throws std::invalid_argument
// naming the first tensor `from` lacks or whose shape differs.
void CopyParametersAndBuffers(const torch::nn::Module& from, torch::nn::Module& to);

struct TransferCount {
  int copied = 0;   // parameters and buffers with the same name and shape in both
  int skipped = 0;  // tensors of `to` left as they were
};

// The parameters and buffers of `to` whose name and shape match one of `from`, copied.
TransferCount CopyMatchingTensors(const torch::nn::Module& from, torch::nn::Module& to);

// Every parameter and floating-point buffer of `to` set to sum_i fractions[i] * the same-named tensor of
// from[i] (computed in double precision); integer buffers (batch counters) are copied from from[0]. Throws
// std::invalid_argument when the counts differ or a tensor is missing or of another shape in a source.
void AverageParametersAndBuffers(const std::vector<const torch::nn::Module*>& from, const std::vector<double>& fractions,
                                 torch::nn::Module& to);

}  // namespace colmapx
