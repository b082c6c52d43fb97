#include "model/parameter_transfer.h"

#include <stdexcept>
#include <string>

namespace colmapx {
namespace {

// Copies into each tensor of `to` its match in `from`; `strict` throws on a missing or mis-shaped one.
TransferCount CopyTensors(const torch::OrderedDict<std::string, torch::Tensor>& from,
                          torch::OrderedDict<std::string, torch::Tensor> to, bool strict) {
  TransferCount count;
  torch::NoGradGuard no_grad;
  for (auto& item : to) {
    const torch::Tensor* source = from.find(item.key());
    if (source == nullptr || !source->sizes().equals(item.value().sizes())) {
      if (strict) {
        throw std::invalid_argument("tensor '" + item.key() + "': " +
                                    (source == nullptr ? "missing in the source" : "of another shape in the source"));
      }
      ++count.skipped;
      continue;
    }
    item.value().copy_(*source);
    ++count.copied;
  }
  return count;
}

}  // namespace

void CopyParametersAndBuffers(const torch::nn::Module& from, torch::nn::Module& to) {
  CopyTensors(from.named_parameters(), to.named_parameters(), true);
  CopyTensors(from.named_buffers(), to.named_buffers(), true);
}

TransferCount CopyMatchingTensors(const torch::nn::Module& from, torch::nn::Module& to) {
  const TransferCount parameters = CopyTensors(from.named_parameters(), to.named_parameters(), false);
  const TransferCount buffers = CopyTensors(from.named_buffers(), to.named_buffers(), false);
  return {parameters.copied + buffers.copied, parameters.skipped + buffers.skipped};
}

}  // namespace colmapx
