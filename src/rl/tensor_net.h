#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

#include "rl/archive.h"

namespace plcbc::rl {

/// DPPO's networks, differentiated by libtorch's autograd (the off-policy learners use rl/nn.h).
/// A ReLU MLP whose parameters all live in ONE flat float32 tensor (weights row-major, then the
/// bias, layer by layer). One tensor per network keeps the optimiser, the soft target update
/// and checkpointing at one op each, which is most of the speed of a small-network update.
struct FlatMlp {
  std::vector<int64_t> sizes;  // {in, hidden..., out}
  torch::Tensor flat;          // all parameters; requires_grad for online networks
};

/// PyTorch's default Linear initialisation (U(+-1/sqrt(fan_in)) for weights and biases), drawn
/// from the global torch generator (seeded by torch::manual_seed).
FlatMlp make_mlp(const std::vector<int64_t>& sizes);
/// y = MLP(x) using the parameters in `params` (net.flat, or net.flat.detach() to stop
/// gradients into the network while still differentiating with respect to x).
torch::Tensor mlp_forward(const FlatMlp& net, const torch::Tensor& params, const torch::Tensor& x);
inline torch::Tensor mlp_forward(const FlatMlp& net, const torch::Tensor& x) {
  return mlp_forward(net, net.flat, x);
}

/// Adam (Kingma & Ba; PyTorch's update without weight decay or amsgrad) over a list of tensors.
struct AdamState {
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  int64_t step = 0;
  std::vector<torch::Tensor> m, v;  // first and second moments, one per parameter
};
AdamState make_adam(const std::vector<torch::Tensor>& params, double lr);
/// params -= lr * mhat / (sqrt(vhat) + eps), in place, no gradient tracking.
void adam_step(AdamState& opt, const std::vector<torch::Tensor>& params,
               const std::vector<torch::Tensor>& grads);

/// Checkpoint helpers: nested archives keep one file self-describing.
void save_mlp(torch::serialize::OutputArchive& ar, const std::string& key, const FlatMlp& net);
void load_mlp(torch::serialize::InputArchive& ar, const std::string& key, FlatMlp& net);
void save_adam(torch::serialize::OutputArchive& ar, const std::string& key, const AdamState& o);
void load_adam(torch::serialize::InputArchive& ar, const std::string& key, AdamState& o);
/// Copies `src` into `dst` in place (keeps dst's requires_grad); sizes must agree.
void assign(torch::Tensor& dst, const torch::Tensor& src, const std::string& what);

}  // namespace plcbc::rl
