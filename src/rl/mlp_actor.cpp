#include "rl/mlp_actor.h"

#include <cmath>

#include "rl/archive.h"

namespace plcbc::rl {

MlpActor::MlpActor(const OffPolicyConfig& cfg, const ActionBox& box, int n_obs,
                   std::mt19937_64& init)
    : tau_(cfg.tau), mid_(0.5 * (box.high + box.low)), half_(box.half()) {
  const int m = static_cast<int>(box.low.size());
  net_ = nn::make_mlp<float>({n_obs, cfg.hidden, cfg.hidden, m}, init);
  target_ = net_;
  opt_ = nn::make_adam<float>(net_.params.size(), cfg.actor_lr);
}

void MlpActor::squash(const nn::Mat<float>& z, nn::Mat<double>& out) const {
  out = (z.cast<double>().array().tanh().colwise() * half_.array()).colwise() + mid_.array();
}

Eigen::VectorXd MlpActor::act(const Observation& o) {
  const nn::Vec<float> z = nn::forward_one(net_, nn::Vec<float>(o.obs.cast<float>()));
  return (mid_.array() + half_.array() * z.cast<double>().array().tanh()).matrix();
}

void MlpActor::target_actions(const Batch& b, nn::Mat<double>& u2) {
  // Its own tape and output: the online pass of mean() stays intact for gradient().
  squash(nn::forward(target_, b.next_state, target_tape_), u2);
}

const nn::Mat<double>& MlpActor::forward(const nn::Mat<float>& obs) {
  squash(nn::forward(net_, obs, tape_), mu_);
  return mu_;
}

const nn::Mat<double>& MlpActor::mean(const Batch& b) {
  obs_ = b.state_action.topRows(b.state_action.rows() - mid_.size());
  return forward(obs_);
}

const nn::Vec<float>& MlpActor::gradient(const nn::Mat<double>& du) {
  // d mu / d z = half * (1 - tanh(z)^2), with tanh(z) = (mu - mid) / half.
  const auto t = (mu_.array().colwise() - mid_.array()).colwise() / half_.array();
  dz_ = (du.array() * ((1.0 - t.square()).colwise() * half_.array())).cast<float>();
  nn::backward(net_, tape_, dz_, &grad_, nullptr);
  return grad_;
}

void MlpActor::step(const nn::Mat<double>& du, nn::Adam<float>& opt) {
  nn::adam_step(opt, net_.params, gradient(du));
}

void MlpActor::learn(const nn::Mat<double>& dmu) {
  step(dmu, opt_);
  nn::soft_update(target_.params, net_.params, tau_);
}

void MlpActor::save(torch::serialize::OutputArchive& ar) const {
  save_net(ar, "actor", net_);
  save_net(ar, "actor_target", target_);
  save_adam(ar, "actor_opt", opt_);
}

void MlpActor::load(torch::serialize::InputArchive& ar) {
  load_net(ar, "actor", net_);
  load_net(ar, "actor_target", target_);
  load_adam(ar, "actor_opt", opt_);
}

}  // namespace plcbc::rl
