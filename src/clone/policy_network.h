#pragma once
#include <torch/nn/module.h>
#include <torch/nn/pimpl.h>
#include <torch/types.h>

namespace plcbc {

/// The policy network of the paper's Section 4.2.2: N_p affine perceptrons
///   pi_r(x) = W_r x + b_r,  W_r = F_r(0:m, :), b_r = g_r(0:m)  (the u0 block of region r),
/// held as batched tensors so a batch of states is evaluated in one pass. Trainable, float64.
class PolicyNetworkImpl : public torch::nn::Module {
 public:
  /// weight: [N_p, m, n]; bias: [N_p, m].
  PolicyNetworkImpl(const torch::Tensor& weight, const torch::Tensor& bias);

  /// u_b = W_{region_b} x_b + b_{region_b}: x [B, n], region long [B] in [0, N_p) -> [B, m].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& region);
  /// Every region's action for every state: [B, N_p, m].
  torch::Tensor forward_all(const torch::Tensor& x);

  int64_t n_regions() const { return weight.size(0); }
  int64_t n_outputs() const { return weight.size(1); }
  int64_t n_inputs() const { return weight.size(2); }

  torch::Tensor weight;  // parameter [N_p, m, n]
  torch::Tensor bias;    // parameter [N_p, m]
};
TORCH_MODULE(PolicyNetwork);

}  // namespace plcbc
