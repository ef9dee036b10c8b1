#pragma once
#include <torch/serialize/archive.h>
#include <torch/types.h>

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

namespace plcbc::rl {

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
/// An independent copy without gradient tracking (a target network).
FlatMlp detached_copy(const FlatMlp& net);
/// y = MLP(x) using the parameters in `params` (net.flat, or net.flat.detach() to stop
/// gradients into the network while still differentiating with respect to x).
torch::Tensor mlp_forward(const FlatMlp& net, const torch::Tensor& params, const torch::Tensor& x);
inline torch::Tensor mlp_forward(const FlatMlp& net, const torch::Tensor& x) {
  return mlp_forward(net, net.flat, x);
}
/// The same MLP on ONE input, in Eigen on the float parameters in place (no tensors, no
/// autograd): acting calls a network once per env step, where torch's per-op dispatch costs
/// more than the arithmetic. Equal to mlp_forward up to float round-off (summation order).
Eigen::VectorXf mlp_forward_one(const FlatMlp& net, const Eigen::VectorXf& x);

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

/// target <- tau * online + (1 - tau) * target, in place.
void soft_update(torch::Tensor& target, const torch::Tensor& online, double tau);

/// Checkpoint helpers: nested archives keep one file self-describing.
void save_mlp(torch::serialize::OutputArchive& ar, const std::string& key, const FlatMlp& net);
void load_mlp(torch::serialize::InputArchive& ar, const std::string& key, FlatMlp& net);
void save_adam(torch::serialize::OutputArchive& ar, const std::string& key, const AdamState& o);
void load_adam(torch::serialize::InputArchive& ar, const std::string& key, AdamState& o);
void save_string(torch::serialize::OutputArchive& ar, const std::string& key, const std::string& s);
std::string load_string(torch::serialize::InputArchive& ar, const std::string& key);
void save_int(torch::serialize::OutputArchive& ar, const std::string& key, int64_t v);
int64_t load_int(torch::serialize::InputArchive& ar, const std::string& key);
/// Copies `src` into `dst` in place (keeps dst's requires_grad); sizes must agree.
void assign(torch::Tensor& dst, const torch::Tensor& src, const std::string& what);

}  // namespace plcbc::rl
