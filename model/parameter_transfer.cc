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

// Sets each tensor of `to` to the fraction-weighted sum of its matches in `from` (integer tensors: from[0]'s).
void AverageTensors(const std::vector<torch::OrderedDict<std::string, torch::Tensor>>& from,
                    const std::vector<double>& fractions, torch::OrderedDict<std::string, torch::Tensor> to) {
  torch::NoGradGuard no_grad;
  for (auto& item : to) {
    std::vector<torch::Tensor> sources;
    for (const auto& tensors : from) {
      const torch::Tensor* source = tensors.find(item.key());
      if (source == nullptr || !source->sizes().equals(item.value().sizes())) {
        throw std::invalid_argument("tensor '" + item.key() + "': " +
                                    (source == nullptr ? "missing in a source" : "of another shape in a source"));
      }
      sources.push_back(*source);
    }
    if (!item.value().is_floating_point()) {
      item.value().copy_(sources.front());
      continue;
    }
    torch::Tensor sum = torch::zeros(item.value().sizes(), item.value().options().dtype(torch::kDouble));
    for (size_t i = 0; i < sources.size(); ++i) sum.add_(sources[i].to(torch::kDouble), fractions[i]);
    item.value().copy_(sum);
  }
}

}  // namespace

void CopyParametersAndBuffers(const torch::nn::Module& from, torch::nn::Module& to) {
  CopyTensors(from.named_parameters(), to.named_parameters(), true);
  CopyTensors(from.named_buffers(), to.named_buffers(), true);
}

void AverageParametersAndBuffers(const std::vector<const torch::nn::Module*>& from, const std::vector<double>& fractions,
                                 torch::nn::Module& to) {
  if (from.empty() || from.size() != fractions.size()) {
    throw std::invalid_argument("averaging needs one fraction per source module and at least one source");
  }
  std::vector<torch::OrderedDict<std::string, torch::Tensor>> parameters, buffers;
  for (const torch::nn::Module* module : from) {
    parameters.push_back(module->named_parameters());
    buffers.push_back(module->named_buffers());
  }
  AverageTensors(parameters, fractions, to.named_parameters());
  AverageTensors(buffers, fractions, to.named_buffers());
}

TransferCount CopyMatchingTensors(const torch::nn::Module& from, torch::nn::Module& to) {
  const TransferCount parameters = CopyTensors(from.named_parameters(), to.named_parameters(), false);
  const TransferCount buffers = CopyTensors(from.named_buffers(), to.named_buffers(), false);
  return {parameters.copied + buffers.copied, parameters.skipped + buffers.skipped};
}

}  // namespace colmapx
