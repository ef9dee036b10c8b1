#include "rl/residual.h"

#include <torch/torch.h>

namespace plcbc::rl {

Residual make_residual(int64_t s_size, int64_t m, int hidden, double lr) {
  Residual r;
  r.net = make_mlp({s_size + m, hidden, hidden, m});
  {
    torch::NoGradGuard no_grad;
    const int64_t last = m * (hidden + 1);  // the output layer's weights and biases come last
    r.net.flat.narrow(0, r.net.flat.numel() - last, last).zero_();
  }
  r.target = detached_copy(r.net);
  r.reference = detached_copy(r.net);
  r.opt = make_adam({r.net.flat}, lr);
  return r;
}

torch::Tensor residual_forward(const FlatMlp& net, const torch::Tensor& params,
                               const torch::Tensor& s, const torch::Tensor& mu) {
  const auto in = torch::cat({s.to(torch::kFloat), mu.to(torch::kFloat)}, 1);
  return mlp_forward(net, params, in).to(torch::kDouble);
}

Eigen::VectorXd residual_act(const Residual& r, const Eigen::VectorXd& s,
                             const Eigen::VectorXd& mu) {
  Eigen::VectorXf in(s.size() + mu.size());
  in << s.cast<float>(), mu.cast<float>();
  return mlp_forward_one(r.net, in).cast<double>();
}

void save_residual(torch::serialize::OutputArchive& ar, const Residual& r) {
  save_mlp(ar, "residual", r.net);
  save_mlp(ar, "residual_target", r.target);
  save_mlp(ar, "residual_reference", r.reference);
  save_adam(ar, "residual_opt", r.opt);
}

void load_residual(torch::serialize::InputArchive& ar, Residual& r) {
  load_mlp(ar, "residual", r.net);
  load_mlp(ar, "residual_target", r.target);
  load_mlp(ar, "residual_reference", r.reference);
  load_adam(ar, "residual_opt", r.opt);
}

}  // namespace plcbc::rl
