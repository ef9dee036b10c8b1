#include "clone/policy_network.h"

#include <torch/torch.h>

#include <string>

#include "common/errors.h"

namespace plcbc {

PolicyNetworkImpl::PolicyNetworkImpl(const torch::Tensor& w, const torch::Tensor& b) {
  if (w.dim() != 3 || b.dim() != 2 || w.size(0) != b.size(0) || w.size(1) != b.size(1))
    throw InputError("clone: policy network needs weight [N_p, m, n] and bias [N_p, m]");
  weight = register_parameter("weight", w.to(torch::kDouble).clone());
  bias = register_parameter("bias", b.to(torch::kDouble).clone());
}

torch::Tensor PolicyNetworkImpl::forward(const torch::Tensor& x, const torch::Tensor& region) {
  if (x.dim() != 2 || x.size(1) != n_inputs() || region.dim() != 1 || region.size(0) != x.size(0) ||
      region.scalar_type() != torch::kLong)
    throw InputError("clone: policy forward needs x [B, " + std::to_string(n_inputs()) +
                     "] and a long region index [B]");
  if (region.numel() > 0 &&
      (region.min().item<int64_t>() < 0 || region.max().item<int64_t>() >= n_regions()))
    throw InputError("clone: region index out of range [0, " + std::to_string(n_regions()) + ")");
  const auto W = weight.index_select(0, region);  // [B, m, n]
  return torch::bmm(W, x.unsqueeze(2)).squeeze(2) + bias.index_select(0, region);
}

torch::Tensor PolicyNetworkImpl::forward_all(const torch::Tensor& x) {
  if (x.dim() != 2 || x.size(1) != n_inputs())
    throw InputError("clone: policy forward_all needs x [B, " + std::to_string(n_inputs()) + "]");
  // [B, n] x [N_p, m, n] -> [B, N_p, m]
  return torch::einsum("pmn,bn->bpm", {weight, x}) + bias.unsqueeze(0);
}

}  // namespace plcbc
